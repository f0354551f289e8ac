// Trailing-edge flaps of the blade (seed §3.5, §4.1; Ch. X dual servo flaps, Ch. XI plain flap):
// geometry, mass and the prescribed higher-harmonic deflection δ_f(ψ) of seed Eq. 7.64. The
// blade model (aeroelastic_model.h) gives the flapped strips the Theodorsen–Garrick flap columns
// of the RFA (rfa.h), the flap drag of Eq. 4.56 and the flap's inertial loads.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace rotorstudy::rotor {

enum class FlapKind : int {
  // Plain flap inside the blade chord: hinge at (1 − chord_fraction) c_b from the leading edge.
  kPlain = 0,
  // Servo flap behind the trailing edge (PHYSICS.md §1.7 [INF]): the section is a plain flap on
  // the extended chord (1 + chord_fraction) c_b, hinge at the blade's trailing edge (PHYSICS.md
  // §2.5 [REC]: "a plain flap on an extended chord of 1.25 c_b").
  kServo = 1,
};
const char* ToString(FlapKind kind);

// Amplitudes of seed Eq. 7.64 for one flap, [δ_2c, δ_2s, δ_3c, δ_3s, δ_4c, δ_4s, δ_5c, δ_5s] in
// radians, trailing edge down positive; ψ the blade azimuth [rad].
struct FlapHarmonics {
  static constexpr int kFirst = 2;
  static constexpr int kLast = 5;
  static constexpr int kSize = 2 * (kLast - kFirst + 1);
  std::array<double, kSize> amplitude_rad{};

  double Deflection(double psi) const;  // δ [rad]
  double Rate(double psi) const;        // dδ/dψ [rad]
  double Accel(double psi) const;       // d²δ/dψ² [rad]
  bool IsZero() const;
};

struct TrailingEdgeFlap {
  std::string name = "flap";
  FlapKind kind = FlapKind::kPlain;
  double chord_fraction = 0.20;  // flap chord / blade chord c_b, in [0, 0.5]
  double span = 0.12;            // spanwise length / R
  double centre = 0.75;          // r/R of the flap centre (PHYSICS.md §1.7: xc is the centre)
  double mass_kg_m = 0.0;        // flap mass per unit span [kg/m] (seed: m_c = 0.0625 m0)
  // Flap centre of gravity aft of the hinge, fraction of the flap chord (PHYSICS.md §3 item 22).
  double cg_fraction = 0.25;
  FlapHarmonics input;  // δ_f(ψ) (Eq. 7.64)

  double inner() const { return centre - 0.5 * span; }  // r/R
  double outer() const { return centre + 0.5 * span; }  // r/R
  bool IsValid(std::string* why) const;
};

// The seed's layouts with their Table 10.2 / §11.2 values; `reference_mass_kg_m` is m0.
// Ch. X: two servo flaps, c_c = 0.25 c_b, L_c = 0.06R at 0.72R ("inboard") and 0.92R
// ("outboard"), m_c = 0.0625 m0. Ch. XI: one plain flap ("flap"), 0.20 c_b, 0.12R at 0.75R, the
// same m_c (PHYSICS.md §3 item 22: the seed gives no plain-flap mass).
std::vector<TrailingEdgeFlap> DualServoFlaps(double reference_mass_kg_m);
std::vector<TrailingEdgeFlap> SinglePlainFlap(double reference_mass_kg_m);

// Flaps lie within [root_cutout, 1] and do not overlap; names are distinct. Empty message = ok.
std::string CheckFlapLayout(const std::vector<TrailingEdgeFlap>& flaps, double root_cutout);

}  // namespace rotorstudy::rotor
