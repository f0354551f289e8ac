// Finite-state attached-flow unsteady aerodynamics in Roger's rational-function form (seed
// §4.1.2–4.1.3, Eqs. 4.12–4.29): coefficient sets C0, C1, C_{n+1} with poles γn, optionally
// tabulated in Mach number, and the per-strip state equation and output evaluated without
// allocation.
#pragma once

#include <array>
#include <complex>
#include <string>
#include <vector>

namespace rotorstudy::rotor {

// Generalized motions h = [W0, W1, D0, D1] (seed Eq. 4.17): W0 = Uα + ḣ (normal velocity at the
// quarter chord, m/s), W1 = bα̇ (linear part, m/s), D0 = Uδf, D1 = bδ̇f (flap, m/s).
inline constexpr int kRfaInputs = 4;
// Generalized loads times U (seed Eq. 4.18 and 4.27): f·U = [CL·U, CM·U, CHm·U] in m/s, with CL
// the lift coefficient L/(ρU²b), CM the moment coefficient about the quarter chord M/(2ρU²b²),
// nose-up positive, and CHm the flap hinge moment coefficient Hm/(2ρU²b²), flap-trailing-edge-down
// positive (seed Eqs. 4.49–4.55).
inline constexpr int kRfaOutputs = 3;
// Largest number of aerodynamic lag terms nL supported (seed uses DLM fits with a few lags).
inline constexpr int kMaxRfaLags = 4;

using RfaMatrix = std::array<std::array<double, kRfaInputs>, kRfaOutputs>;
using RfaComplexMatrix = std::array<std::array<std::complex<double>, kRfaInputs>, kRfaOutputs>;

// One Roger approximant Q̃(s̄) = C0 + C1 s̄ + Σ_{n=1}^{nL} s̄/(s̄ + γn) C_{n+1} (seed Eq. 4.12), s̄ the
// Laplace variable of reduced time t̄ = (1/b)∫U dτ (Eq. 4.19). Rows and columns as above.
struct RfaCoefficients {
  int num_lags = 0;  // nL
  RfaMatrix c0{};    // C0
  RfaMatrix c1{};    // C1
  // lag[n] multiplies s̄/(s̄ + poles[n]); it is the seed's C_{n+2} (C2 for the first lag).
  std::array<RfaMatrix, kMaxRfaLags> lag{};
  std::array<double, kMaxRfaLags> poles{};  // γn > 0

  // Q̃(s̄) of Eq. 4.12 at a complex s̄ (s̄ = ik for harmonic motion at reduced frequency k).
  RfaComplexMatrix Transfer(std::complex<double> s_bar) const;
  // 0 <= num_lags <= kMaxRfaLags, poles finite and > 0, all entries finite.
  bool IsValid(std::string* why) const;
};

enum class RfaLagSet : int { kJones1940 = 0, kBeddoesLeishman = 1 };

// R. T. Jones' approximation of Theodorsen's theory written in Roger form (PHYSICS.md §2.5), with
// compressibility on the circulatory part (gain 1/β and, by default, poles γn β²) and, optionally,
// the Theodorsen–Garrick plain-flap columns. Reference point: quarter chord (pitch axis a = −½).
struct JonesRfaOptions {
  // Incompressible lift-curve slope [1/rad]; thin-airfoil theory gives 2π. All circulatory terms
  // (lift and hinge moment) scale with lift_curve_slope / 2π.
  double lift_curve_slope = 6.283185307179586;
  // Divide the circulatory terms by β = sqrt(1 − M²) (Prandtl–Glauert). Noncirculatory (apparent
  // mass) terms stay incompressible; Mach-tabulated DLM sets (RfaModel::Tabulated) replace both.
  bool prandtl_glauert = true;
  // Mach number at which β is frozen, 0 <= max_mach < 1 (keeps 1/β finite at transonic tips).
  double max_mach = 0.95;
  // With prandtl_glauert: also scale the lag poles by β², γn(M) = γn β², so that the circulatory
  // step response is (1/β)[1 − Σ An exp(−γn β² s)] — the compressible form of the indicial lift
  // (Leishman 1988, J. Aircraft 25(10); Leishman, Principles of Helicopter Aerodynamics, Ch. 8:
  // the circulatory lift builds up over β²s). Without it only the gain is scaled (Prandtl–Glauert
  // on the incompressible Wagner function).
  bool mach_scaled_lags = true;  // AeroelasticOptions sets it (off in forward flight)
  // Lag set An, γn: Jones 1940 (0.165, 0.0455; 0.335, 0.3), which is Wagner's function at M = 0, or
  // Beddoes–Leishman (0.3, 0.14; 0.7, 0.53; Leishman 1988), fitted to compressible indicial
  // responses together with their own compressible noncirculatory terms, which this model does not
  // have (it keeps Theodorsen's incompressible apparent mass), see docs/physics.md §3.3.
  RfaLagSet lag_set = RfaLagSet::kJones1940;
  // Include the plain-flap inputs D0, D1 and the hinge-moment output (seed Eqs. 4.15–4.16, 4.55).
  bool plain_flap = false;
  // Flap hinge position c in semichords aft of mid-chord, −1 < c <= 1 (0.6 = hinge at 0.8 chord,
  // PHYSICS.md §3 item 8; c = 1 is a flap of zero chord, whose columns vanish).
  double flap_hinge = 0.6;

  bool IsValid(std::string* why) const;
};

// A source of Roger coefficient sets as a function of Mach number: either Jones' analytic
// compressible form (gain 1/β, poles γn β²) or a table of sets (e.g. DLM fits, seed Eqs. 4.28–4.29)
// interpolated linearly in Mach (clamped at the table ends). Immutable after construction; cheap to
// copy.
class RfaModel {
 public:
  // Throws InputError when options are invalid.
  static RfaModel JonesTheodorsen(const JonesRfaOptions& options);
  // Sets at strictly increasing Mach numbers, all with the same num_lags and valid. `has_flap`
  // states whether the D0/D1 columns and the hinge row are meaningful. Throws InputError otherwise.
  static RfaModel Tabulated(std::vector<double> mach, std::vector<RfaCoefficients> sets,
                            bool has_flap);

  int num_lags() const { return num_lags_; }
  // Number of output rows carrying states: 2 (CL, CM) without a flap, 3 with one.
  int num_rows() const { return has_flap_ ? 3 : 2; }
  bool has_flap() const { return has_flap_; }
  // Fills *out with the set at Mach number `mach` (clamped to >= 0). No allocation.
  void CoefficientsAt(double mach, RfaCoefficients* out) const;

 private:
  RfaModel() = default;

  bool tabulated_ = false;
  bool has_flap_ = false;
  int num_lags_ = 0;
  // Jones form: incompressible noncirculatory (c0_nc_, c1_nc_) and circulatory parts.
  RfaMatrix c0_nc_{};
  RfaMatrix c1_nc_{};
  RfaMatrix c0_circ_{};
  std::array<RfaMatrix, kMaxRfaLags> lag_circ_{};
  std::array<double, kMaxRfaLags> poles_{};
  bool prandtl_glauert_ = true;
  bool mach_scaled_lags_ = true;
  double max_mach_ = 0.95;
  // Table form.
  std::vector<double> mach_;
  std::vector<RfaCoefficients> sets_;
};

// The two pieces of the output equation (seed Eq. 4.27/4.29) kept apart so that loads can be formed
// without dividing by U: f·U = static_and_lag + (b/U)·rate, with static_and_lag = C0 h + D xa and
// rate = C1 ḣ (both m/s). Dimensional lift is then ρb(U·static_and_lag[0] + b·rate[0]).
struct RfaOutputParts {
  std::array<double, kRfaOutputs> static_and_lag{};
  std::array<double, kRfaOutputs> rate{};
};

// State equation ẋa = (U/b) R xa + E ḣ (seed Eq. 4.26/4.28) for one strip. xa holds num_lags blocks
// of `rows` states (block n, row r at xa[n*rows + r]; units m/s like f·U). `speed` is the decay
// speed U >= 0 [m/s] (callers pass |U_T| so that reverse flow stays stable), b the semichord [m],
// h_dot = dh/dt [m/s²]. No allocation.
void RfaStateDerivative(const RfaCoefficients& c, int rows, double speed, double semichord,
                        const double* h_dot, const double* xa, double* xa_dot);

// Output parts for one strip (see RfaOutputParts). With use_lags = false the lag states are
// ignored (quasi-steady C0 + C1 model, xa may be null).
RfaOutputParts RfaOutput(const RfaCoefficients& c, int rows, bool use_lags, const double* h,
                         const double* h_dot, const double* xa);

}  // namespace rotorstudy::rotor
