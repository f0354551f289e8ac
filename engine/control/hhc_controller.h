// Higher-harmonic control (seed §7.5, Eqs. 7.65–7.72; PHYSICS.md §2.16): a quasi-static local
// model z = z0 + T u of the controlled vector z against the flap input u (flap_input.h), the
// cost J = zᵀQz + uᵀW_u u with W_u = c_wu·I, the optimal input of the model, a relaxed update
// toward it, T identified by finite differences and refined by Broyden updates, and c_wu tuned
// on the model so that the peak flap deflection stays within ±band of its limit. The plant (the
// rotor's periodic response for a flap input) is a function the caller supplies; z is in the
// caller's units (hub-load cos/sin components in N and N m, noise harmonics in Pa, J_P), and Q
// carries their weights.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace rotorstudy::control {

struct HhcSettings {
  double relaxation = 0.5;      // α_r in (0, 1] (Eqs. 7.70–7.71; PHYSICS.md §2.16 [REC])
  int updates = 8;              // controller updates after the identification
  double flap_limit_deg = 4.0;  // δ_max (Eq. 7.72)
  double limit_band = 0.05;     // c_wu is tuned until the peak is within ±band·δ_max
  bool tune_weight = true;      // false: W_u = weight·I as given
  double weight = 0.0;          // c_wu when not tuned [z units² / deg²]
  double identification_step_deg = 0.5;  // finite-difference step of each input
  bool broyden = true;                   // refine T after each update
  double broyden_min_step_deg = 1e-9;    // a smaller ‖Δu‖ skips the Broyden update
  // Safeguarded updates [INF]: an update whose measured J (with its own c_wu) exceeds the J of
  // the input it started from is rejected — the controller stays at that input, keeps the
  // measurement for Broyden's update of T and halves its step factor; an accepted update doubles
  // the factor back up to α_r. The final input is the last accepted one. A quasi-static linear
  // model overshoots where the controlled quantity is quadratic in u (power near its optimum) or
  // where the wake undoes part of a large step; the seed's plain relaxation (false) then
  // oscillates. An update whose plant call fails (a re-solve that does not converge) is
  // rejected the same way — its J is unknown; no history entry, HhcResult::failed_updates says
  // why — where without the safeguard it ends the run.
  bool safeguard = true;
  // Entries of z whose curvature in u is identified and modelled (the power ratio, quadratic
  // in the input near its optimum): the identification then takes central differences, ±step
  // per input (2 n_u calls instead of n_u), which also removes the curvature's bias from T.
  std::vector<int> curvature_outputs;
  // Wake probes [INF], used when RunHhc identifies T on a separate, cheaper plant (the rotor in
  // its frozen wake): each probe solves the full plant at the first update's planned input,
  // scales T by the factor that best explains the probe's change of z (in Q's norm) and makes
  // T satisfy the probe's secant (Broyden). A frozen wake leaves out how the wake answers a flap
  // input (it undoes about half of the direct effect at the standard level), a uniform factor
  // on T; the secant corrects the rest along the probed direction. The probes do not move the
  // controller: its updates then start from the corrected T.
  int wake_probes = 1;
};

// Throws UsageError "HhcSettings.field = value: rule" for settings outside their ranges.
void CheckHhcSettings(const HhcSettings& settings);

// The optimum of the local model z = z_k + T (u − u_k) (Eq. 7.69):
// u* = −(TᵀQT + c_wu I)⁻¹ Tᵀ Q (z_k − T u_k). With `curvature` K (a diagonal, n_u entries; empty:
// none), the model's cost has the added term (u − u_k)ᵀ K (u − u_k) — for an entry z_j with the
// diagonal curvature H_j, K = Σ_j Q_jj z_j H_j (the second-order term of z_j², Gauss–Newton on
// the rest): u* = u_k − (TᵀQT + K + c_wu I)⁻¹ (TᵀQ z_k + c_wu u_k).
Eigen::VectorXd OptimalInput(const Eigen::MatrixXd& transfer, const Eigen::MatrixXd& q, double c_wu,
                             const Eigen::VectorXd& z, const Eigen::VectorXd& u,
                             const Eigen::VectorXd& curvature = {});

// The c_wu whose OptimalInput has its peak deflection within ±band of the limit, by bisection on
// log c_wu (monotone: a larger weight gives a smaller input); 1e-12 of TᵀQT's mean diagonal (a
// regularization only) when the nearly unweighted optimum is within the limit already.
double TuneWeight(const Eigen::MatrixXd& transfer, const Eigen::MatrixXd& q,
                  const Eigen::VectorXd& z, const Eigen::VectorXd& u, double flap_limit_deg,
                  double band, const Eigen::VectorXd& curvature = {});

// Broyden's rank-one update, which makes the new T satisfy the secant condition T Δu = Δz:
// T + (Δz − T Δu) Δuᵀ / (Δuᵀ Δu).
Eigen::MatrixXd BroydenUpdate(const Eigen::MatrixXd& transfer, const Eigen::VectorXd& du,
                              const Eigen::VectorXd& dz);

// J = zᵀQz + c_wu uᵀu (Eq. 7.65).
double ControlCost(const Eigen::MatrixXd& q, double c_wu, const Eigen::VectorXd& z,
                   const Eigen::VectorXd& u);

// The combined weighting of two control vectors (Eqs. 7.73–7.74): blockdiag(Wα Q1, (1 − Wα) Q2).
Eigen::MatrixXd CombinedWeights(const Eigen::MatrixXd& q1, const Eigen::MatrixXd& q2,
                                double w_alpha);

// What the plant returns for an input: z, or a failure (an unconverged periodic solution) with
// its reason, which ends the run as data.
struct PlantResponse {
  bool ok = true;
  Eigen::VectorXd z;
  std::string reason;
};
using Plant = std::function<PlantResponse(const Eigen::VectorXd& u)>;

struct HhcUpdate {
  int update = 0;             // 0: the response to the initial input; 1, 2, …: controller updates
  Eigen::VectorXd u, z;       // input [deg] and response
  Eigen::VectorXd predicted;  // the model's z for this u before the plant ran (empty at 0)
  double cost = 0.0;          // J with this update's c_wu
  double c_wu = 0.0;
  double peak_deg = 0.0;
  // The controller moved to this input (always for update 0; false: rejected by the safeguard).
  bool accepted = true;
  double step_factor = 0.0;  // the relaxation used for this update (α_r, or less after rejections)
};

// One wake probe: the full plant's response z at u, the identified model's prediction of it
// before the probe, and the factor it scaled T by.
struct HhcProbe {
  Eigen::VectorXd u, z, predicted;
  double scale = 1.0;
};

// An update the safeguard rejected because its plant call failed.
struct HhcFailedUpdate {
  int update = 0;
  Eigen::VectorXd u;   // the input whose response failed [deg]
  std::string reason;  // the plant's
};

struct HhcResult {
  bool ok = true;
  std::string reason;
  std::vector<HhcUpdate> history;
  std::vector<HhcFailedUpdate> failed_updates;  // in order; each also halved the step
  std::vector<HhcProbe> probes;                 // in order, after the identification
  int identification_calls = 0;      // plant calls of the finite differences and the probes
  std::size_t final_index = 0;       // history entry of the final input (the last accepted update)
  Eigen::MatrixXd initial_transfer;  // identified (or given), before any probe or update
  Eigen::MatrixXd probed_transfer;   // after the wake probes (empty without probes)
  // Row per HhcSettings::curvature_outputs entry: the identified ∂²z_j/∂u_i² [z units / deg²].
  Eigen::MatrixXd curvature;
  Eigen::MatrixXd transfer;  // after the last Broyden update
  int plant_calls = 0;
};

// Told of each entry of the history as it is made (update 0 first), e.g. to keep the plant's
// response of the final input.
using UpdateObserver = std::function<void(const HhcUpdate&)>;

// Runs the controller from u0: identifies T (n_u + 1 plant calls) unless `transfer` is given,
// then `settings.updates` relaxed (and, with `safeguard`, safeguarded) updates, each one plant
// call. The finite differences of the
// identification call `identification` when given (a cheaper local model of the same plant,
// e.g. the rotor with its wake frozen); `settings.wake_probes` full-plant probes then correct
// T before the first update, and Broyden's updates after each.
HhcResult RunHhc(const Plant& plant, const Eigen::VectorXd& u0, const Eigen::MatrixXd& q,
                 const HhcSettings& settings,
                 const std::optional<Eigen::MatrixXd>& transfer = std::nullopt,
                 const Plant* identification = nullptr, const UpdateObserver& observer = {});

}  // namespace rotorstudy::control
