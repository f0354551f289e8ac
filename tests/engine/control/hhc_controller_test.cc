// The HHC controller on a linear quasi-static plant z = z0 + T u (issue "Active control", item
// 5). References: the closed-form optimum of the quadratic cost, computed here by a weighted
// least-squares QR (not the controller's normal equations); the spectral radius of the relaxed
// iteration with a wrong T, from an eigen-decomposition; the secant condition of Broyden's update.
#include "engine/control/hhc_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>

#include "engine/control/flap_input.h"
#include "engine/core/errors.h"

namespace rotorstudy::control {
namespace {

constexpr double kOptimumTolerance = 1e-8;      // deg, issue item 5
constexpr double kContractionTolerance = 0.03;  // relative, k-th root over 80 updates
constexpr int kOutputs = 12;                    // cos and sin of the six 4/rev hub loads
constexpr int kInputs = kInputsPerFlap;         // one flap

// Q_VR = diag(1, 1, 1, 10, 10, 10) on the cos and the sin component of each load (Eq. 10.1).
Eigen::MatrixXd VibrationWeights() {
  Eigen::VectorXd d(kOutputs);
  for (int i = 0; i < kOutputs; ++i) d[i] = (i % 6) < 3 ? 1.0 : 10.0;
  return d.asDiagonal();
}

// A seeded random matrix with entries in [-1, 1] (fixed bits: our own LCG, not <random>'s
// distributions, which differ between standard libraries).
Eigen::MatrixXd RandomMatrix(int rows, int cols, std::uint64_t seed) {
  Eigen::MatrixXd m(rows, cols);
  std::uint64_t s = seed;
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      m(i, j) = static_cast<double>(s >> 11) / static_cast<double>(1ULL << 53) * 2.0 - 1.0;
    }
  }
  return m;
}

Plant LinearPlant(const Eigen::VectorXd& z0, const Eigen::MatrixXd& t) {
  return [z0, t](const Eigen::VectorXd& u) { return PlantResponse{true, z0 + t * u, ""}; };
}

// argmin ‖Q^½ (z0 + T u)‖² + c ‖u‖² by a stacked least-squares QR.
Eigen::VectorXd ClosedFormOptimum(const Eigen::MatrixXd& t, const Eigen::MatrixXd& q,
                                  const Eigen::VectorXd& z0, double c) {
  const Eigen::MatrixXd root = q.diagonal().cwiseSqrt().asDiagonal();
  Eigen::MatrixXd a(t.rows() + t.cols(), t.cols());
  a << root * t, std::sqrt(c) * Eigen::MatrixXd::Identity(t.cols(), t.cols());
  Eigen::VectorXd b(t.rows() + t.cols());
  b << -root * z0, Eigen::VectorXd::Zero(t.cols());
  return a.colPivHouseholderQr().solve(b);
}

struct Problem {
  Eigen::MatrixXd t = RandomMatrix(kOutputs, kInputs, 17) * 50.0;    // N per deg
  Eigen::VectorXd z0 = RandomMatrix(kOutputs, 1, 23).col(0) * 40.0;  // N
  Eigen::MatrixXd q = VibrationWeights();
};

TEST(HhcController, ReachesTheClosedFormOptimumWithExactAndIdentifiedTransfer) {
  const Problem p;
  HhcSettings settings;
  settings.updates = 60;  // (1 − α_r)^60 ≈ 1e-18
  settings.tune_weight = false;
  settings.weight = 0.3;
  const Eigen::VectorXd optimum = ClosedFormOptimum(p.t, p.q, p.z0, settings.weight);
  ASSERT_LT(PeakDeflectionDeg(optimum), settings.flap_limit_deg);  // a problem the limit spares
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(kInputs);
  const HhcResult exact = RunHhc(LinearPlant(p.z0, p.t), u0, p.q, settings, p.t);
  ASSERT_TRUE(exact.ok) << exact.reason;
  EXPECT_LT((exact.history.back().u - optimum).cwiseAbs().maxCoeff(), kOptimumTolerance);
  EXPECT_EQ(exact.plant_calls, 1 + settings.updates);

  const HhcResult identified = RunHhc(LinearPlant(p.z0, p.t), u0, p.q, settings);
  ASSERT_TRUE(identified.ok) << identified.reason;
  EXPECT_EQ(identified.plant_calls, 1 + kInputs + settings.updates);
  EXPECT_LT((identified.initial_transfer - p.t).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((identified.history.back().u - optimum).cwiseAbs().maxCoeff(), kOptimumTolerance);
  // The cost falls at every update toward its optimum, and the model predicts a linear plant.
  for (std::size_t k = 1; k < identified.history.size(); ++k) {
    EXPECT_LE(identified.history[k].cost, identified.history[k - 1].cost * (1.0 + 1e-12)) << k;
    EXPECT_LT((identified.history[k].predicted - identified.history[k].z).norm(),
              1e-9 * identified.history[k].z.norm() + 1e-9)
        << k;
  }
}

TEST(HhcController, RelaxedIterationContractsAtTheSpectralRadiusOfItsMatrix) {
  // A wrong model T̂ = T (I + E) without Broyden updates: u_{k+1} − u_fix = M (u_k − u_fix) with
  // M = I − α_r K̂ T, K̂ = (T̂ᵀQT̂)⁻¹T̂ᵀQ (W_u = 0).
  const Problem p;
  const Eigen::MatrixXd t_hat = p.t * (Eigen::MatrixXd::Identity(kInputs, kInputs) +
                                       0.35 * RandomMatrix(kInputs, kInputs, 5));
  HhcSettings settings;
  settings.updates = 80;
  settings.tune_weight = false;
  settings.weight = 0.0;
  settings.broyden = false;
  settings.safeguard = false;  // the seed's plain relaxation, whose matrix this is
  const Eigen::MatrixXd k_hat =
      (t_hat.transpose() * p.q * t_hat).ldlt().solve(t_hat.transpose() * p.q);
  const Eigen::MatrixXd m =
      Eigen::MatrixXd::Identity(kInputs, kInputs) - settings.relaxation * k_hat * p.t;
  const double rho = m.eigenvalues().cwiseAbs().maxCoeff();
  ASSERT_LT(rho, 0.97) << "choose a perturbation the iteration survives";
  ASSERT_GT(rho, 0.55) << "choose a perturbation that slows the iteration visibly";
  // The fixed point: u = −K̂ (z0 + (T − T̂) u).
  const Eigen::VectorXd u_fix =
      (Eigen::MatrixXd::Identity(kInputs, kInputs) + k_hat * (p.t - t_hat))
          .colPivHouseholderQr()
          .solve(-k_hat * p.z0);
  const HhcResult run =
      RunHhc(LinearPlant(p.z0, p.t), Eigen::VectorXd::Zero(kInputs), p.q, settings, t_hat);
  ASSERT_TRUE(run.ok) << run.reason;
  const double e0 = (run.history[20].u - u_fix).norm();
  const double ek = (run.history.back().u - u_fix).norm();
  const double measured = std::pow(ek / e0, 1.0 / (settings.updates - 20));
  EXPECT_NEAR(measured, rho, kContractionTolerance * rho);
}

TEST(HhcController, TunesTheWeightSoThatThePeakDeflectionIsWithinFivePercentOfTheLimit) {
  Problem p;
  p.z0 *= 25.0;  // the unweighted optimum would deflect the flap far beyond 4°
  ASSERT_GT(PeakDeflectionDeg(ClosedFormOptimum(p.t, p.q, p.z0, 1e-12)), 8.0);
  HhcSettings settings;
  settings.updates = 40;
  const HhcResult run =
      RunHhc(LinearPlant(p.z0, p.t), Eigen::VectorXd::Zero(kInputs), p.q, settings, p.t);
  ASSERT_TRUE(run.ok) << run.reason;
  const HhcUpdate& last = run.history.back();
  EXPECT_NEAR(last.peak_deg, settings.flap_limit_deg,
              settings.limit_band * settings.flap_limit_deg);
  EXPECT_GT(last.c_wu, 0.0);
  // The converged input is the weighted optimum for the weight found.
  EXPECT_LT((last.u - ClosedFormOptimum(p.t, p.q, p.z0, last.c_wu)).cwiseAbs().maxCoeff(), 1e-6);
  // A problem within the limit keeps (practically) no weight.
  const Problem small;
  EXPECT_LT(TuneWeight(small.t, small.q, small.z0, Eigen::VectorXd::Zero(kInputs), 4.0, 0.05),
            1e-6);
}

TEST(HhcController, BroydenUpdateMeetsTheSecantCondition) {
  const Eigen::MatrixXd t = RandomMatrix(kOutputs, kInputs, 3);
  const Eigen::VectorXd du = RandomMatrix(kInputs, 1, 4).col(0);
  const Eigen::VectorXd dz = RandomMatrix(kOutputs, 1, 6).col(0);
  const Eigen::MatrixXd updated = BroydenUpdate(t, du, dz);
  EXPECT_LT((updated * du - dz).norm(), 1e-13 * dz.norm());
  // Directions orthogonal to Δu are unchanged.
  Eigen::VectorXd w = RandomMatrix(kInputs, 1, 8).col(0);
  w -= w.dot(du) / du.squaredNorm() * du;
  EXPECT_LT((updated * w - t * w).norm(), 1e-13 * (t * w).norm());
}

TEST(HhcController, CombinedWeightsAreBlockDiagonalInWAlpha) {
  const Eigen::MatrixXd q =
      CombinedWeights(VibrationWeights(), 100.0 * Eigen::MatrixXd::Identity(12, 12), 0.25);
  EXPECT_EQ(q.rows(), 24);
  EXPECT_DOUBLE_EQ(q(3, 3), 2.5);
  EXPECT_DOUBLE_EQ(q(12, 12), 75.0);
  EXPECT_EQ(q.topRightCorner(12, 12).cwiseAbs().sum(), 0.0);
}

// A power-like plant: one output z(u) = 1 + gᵀu + ½ h uᵀu (the power ratio J_P/J_P,0 near its
// optimum, quadratic in the input), whose least z, 1 − |g|²/(2h) at u* = −g/h, lies inside the
// 4° limit. The linear model z ≈ z_k + T (u − u_k) sees no optimum and drives the tuned input to
// the limit, where z is larger again.
struct PowerLikePlant {
  Eigen::VectorXd g = RandomMatrix(kInputs, 1, 41).col(0) * 0.004;  // per deg
  double h = 0.01;                                                  // per deg²
  Plant plant() const {
    return [g = g, h = h](const Eigen::VectorXd& u) {
      Eigen::VectorXd z(1);
      z[0] = 1.0 + g.dot(u) + 0.5 * h * u.squaredNorm();
      return PlantResponse{true, z, ""};
    };
  }
  double least() const { return 1.0 - g.squaredNorm() / (2.0 * h); }
};

TEST(HhcController, SafeguardRejectsUpdatesThatRaiseTheCostWhereTheModelOvershoots) {
  const PowerLikePlant p;
  const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(1, 1);
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(kInputs);
  ASSERT_LT(PeakDeflectionDeg(-p.g / p.h), 4.0) << "the optimum must lie inside the limit";
  HhcSettings settings;
  settings.updates = 15;
  // Premise: the seed's plain relaxation raises the cost at some update (it overshoots).
  settings.safeguard = false;
  const HhcResult plain = RunHhc(p.plant(), u0, q, settings);
  ASSERT_TRUE(plain.ok) << plain.reason;
  bool rose = false;
  for (std::size_t k = 1; k < plain.history.size(); ++k) {
    const HhcUpdate& h = plain.history[k];
    const HhcUpdate& before = plain.history[k - 1];
    rose = rose || h.cost > ControlCost(q, h.c_wu, before.z, before.u);
  }
  ASSERT_TRUE(rose) << "choose a plant on which the linear model overshoots";

  settings.safeguard = true;
  const HhcResult run = RunHhc(p.plant(), u0, q, settings);
  ASSERT_TRUE(run.ok) << run.reason;
  ASSERT_EQ(run.history.size(), 16u);
  std::size_t at = 0;  // the input the controller stands on
  int rejected = 0;
  for (std::size_t k = 1; k < run.history.size(); ++k) {
    const HhcUpdate& h = run.history[k];
    const HhcUpdate& from = run.history[at];
    const double from_cost = ControlCost(q, h.c_wu, from.z, from.u);
    EXPECT_EQ(h.accepted, h.cost <= from_cost) << k;
    if (h.accepted) {
      at = k;
    } else {
      ++rejected;
      // A rejection halves the step factor of the next update.
      if (k + 1 < run.history.size()) {
        EXPECT_DOUBLE_EQ(run.history[k + 1].step_factor, 0.5 * h.step_factor) << k;
      }
    }
  }
  EXPECT_GT(rejected, 0);
  EXPECT_EQ(run.final_index, at);
  EXPECT_LT(run.history[run.final_index].z[0], 1.0);
}

// The same plant with its curvature identified (central differences) and modelled: T is then the
// exact gradient, the identified curvature h, and the controller reaches the plant's optimum
// u* = −g/h (inside the limit, so c_wu stays a regularization) — references in closed form.
TEST(HhcController, ModelledCurvatureReachesTheOptimumOfAQuadraticPlant) {
  const PowerLikePlant p;
  const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(1, 1);
  HhcSettings settings;
  settings.updates = 30;  // (1 − α_r)^30 ≈ 1e-9
  settings.curvature_outputs = {0};
  const HhcResult run = RunHhc(p.plant(), Eigen::VectorXd::Zero(kInputs), q, settings);
  ASSERT_TRUE(run.ok) << run.reason;
  EXPECT_EQ(run.plant_calls, 1 + 2 * kInputs + settings.updates);
  EXPECT_LT((run.initial_transfer.row(0).transpose() - p.g).cwiseAbs().maxCoeff(), 1e-12);
  ASSERT_EQ(run.curvature.rows(), 1);
  EXPECT_LT((run.curvature.row(0).array() - p.h).abs().maxCoeff(), 1e-9);
  const Eigen::VectorXd optimum = -p.g / p.h;
  EXPECT_LT((run.history[run.final_index].u - optimum).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(run.history[run.final_index].z[0], p.least(), 1e-12);
  // The model with its curvature predicts this plant exactly.
  for (std::size_t k = 1; k < run.history.size(); ++k) {
    EXPECT_NEAR(run.history[k].predicted[0], run.history[k].z[0], 1e-12) << k;
  }
}

// The wake probe on a linear plant whose identification model (the frozen wake's) answers at
// twice the plant's gain: one probe finds the factor 0.5 and leaves T exact (κ T_id = T fits the
// probe with no residual for the secant), so every update's prediction is the plant's response;
// without the probe the first update over-predicts its change by the factor 2.
TEST(HhcController, AWakeProbeCorrectsAnIdentificationModelOfTheWrongGain) {
  const Problem p;
  const Plant identification = LinearPlant(p.z0, 2.0 * p.t);
  HhcSettings settings;
  settings.updates = 3;
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(kInputs);
  const HhcResult probed =
      RunHhc(LinearPlant(p.z0, p.t), u0, p.q, settings, std::nullopt, &identification);
  ASSERT_TRUE(probed.ok) << probed.reason;
  EXPECT_EQ(probed.plant_calls, 1 + kInputs + 1 + settings.updates);
  EXPECT_EQ(probed.identification_calls, kInputs + 1);
  ASSERT_EQ(probed.probes.size(), 1u);
  EXPECT_NEAR(probed.probes[0].scale, 0.5, 1e-10);
  EXPECT_LT((probed.initial_transfer - 2.0 * p.t).norm(), 1e-8 * p.t.norm());
  EXPECT_LT((probed.probed_transfer - p.t).norm(), 1e-10 * p.t.norm());
  for (std::size_t k = 1; k < probed.history.size(); ++k) {
    EXPECT_LT((probed.history[k].predicted - probed.history[k].z).norm(),
              1e-9 * probed.history[0].z.norm())
        << k;
  }

  settings.wake_probes = 0;
  const HhcResult unprobed =
      RunHhc(LinearPlant(p.z0, p.t), u0, p.q, settings, std::nullopt, &identification);
  ASSERT_TRUE(unprobed.ok) << unprobed.reason;
  EXPECT_TRUE(unprobed.probes.empty());
  EXPECT_EQ(unprobed.plant_calls, 1 + kInputs + settings.updates);
  const HhcUpdate& one = unprobed.history[1];
  const Eigen::VectorXd predicted = one.predicted - p.z0, actual = one.z - p.z0;
  EXPECT_LT((predicted - 2.0 * actual).norm(), 1e-9 * actual.norm());
}

// The linear plant of p whose third call (update 2 with T given) fails with `reason`.
Plant FailingAtThirdCall(const Problem& p, const std::string& reason) {
  return [&p, reason, calls = 0](const Eigen::VectorXd& u) mutable {
    if (++calls == 3) return PlantResponse{false, {}, reason};
    return PlantResponse{true, p.z0 + p.t * u, ""};
  };
}

TEST(HhcController, APlantThatFailsEndsTheRunAsDataWithTheReason) {
  const Problem p;
  const Plant failing = FailingAtThirdCall(p, "trim not converged");
  HhcSettings plain;
  plain.safeguard = false;
  const HhcResult run = RunHhc(failing, Eigen::VectorXd::Zero(kInputs), p.q, plain, p.t);
  EXPECT_FALSE(run.ok);
  EXPECT_EQ(run.reason, "update 2: trim not converged");
  EXPECT_EQ(run.history.size(), 2u);  // the start and update 1
  HhcSettings bad;
  bad.relaxation = 1.5;
  EXPECT_THROW(RunHhc(failing, Eigen::VectorXd::Zero(kInputs), p.q, bad), UsageError);
}

// With the safeguard a failed update is a rejected one: the controller stays at its input,
// halves the step, and the next update starts from there; the run goes on and says why.
TEST(HhcController, TheSafeguardRejectsAnUpdateWhosePlantCallFails) {
  const Problem p;
  const Plant failing = FailingAtThirdCall(p, "wake not converged");
  HhcSettings settings;
  settings.updates = 4;
  const HhcResult run = RunHhc(failing, Eigen::VectorXd::Zero(kInputs), p.q, settings, p.t);
  ASSERT_TRUE(run.ok) << run.reason;
  ASSERT_EQ(run.failed_updates.size(), 1u);
  EXPECT_EQ(run.failed_updates[0].update, 2);
  EXPECT_EQ(run.failed_updates[0].reason, "update 2: wake not converged");
  EXPECT_EQ(run.plant_calls, 1 + 4);
  ASSERT_EQ(run.history.size(), 4u);  // the start and updates 1, 3, 4
  EXPECT_EQ(run.history[1].update, 1);
  EXPECT_EQ(run.history[2].update, 3);
  // Update 3 starts from update 1's input with half its step factor.
  EXPECT_DOUBLE_EQ(run.history[2].step_factor, 0.5 * run.history[1].step_factor);
  // The failed input was update 1's input plus the full step: not where update 3 went.
  EXPECT_GT((run.failed_updates[0].u - run.history[2].u).norm(), 0.0);
  // On the linear plant every solved update lowers J, so the run still ends below the start.
  EXPECT_LT(run.history.back().cost, run.history.front().cost);
}

}  // namespace
}  // namespace rotorstudy::control
