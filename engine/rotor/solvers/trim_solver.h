// The coupled periodicity + propulsive trim system R(z) = 0 of the forward-flight shooting
// (seed §6.4, Eqs. 6.37–6.50; PHYSICS.md §2.9, §2.11 [REC]) and its two solvers behind one
// interface: our Broyden iteration (rank-one "good" updates of a finite-difference Jacobian,
// per-component step limits; Dennis & Schnabel, Numerical Methods for Unconstrained
// Optimization, §8.1) and KINSOL's Newton iteration with line search (KIN_LINESEARCH, dense
// linear solver; Dennis & Schnabel §6.3) on the same Jacobian, Broyden-updated between
// iterations and refreshed by finite differences when the iteration stagnates.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>

namespace rotorstudy::rotor {

enum class TrimSolverMethod : int {
  kBroyden = 0,       // our Broyden iteration (the production default)
  kKinsolNewton = 1,  // KINSOL KIN_LINESEARCH, dense, Jacobian from the system
};
const char* ToString(TrimSolverMethod m);

// R(z) with z = [y(0), y'(0), αR, θ0, θ1c, θ1s] (modal coordinates and rates [m, rad], angles
// [rad]) and R = [y(2π) − y(0), y'(2π) − y'(0), trim residuals / W, / (W R)].
struct TrimSystem {
  // R(z) from one revolution at the production step, accepted as the carried state (aerodynamic
  // states, stall switches); false when it is not finite.
  std::function<bool(const Eigen::VectorXd& z, Eigen::VectorXd* r)> residual;
  // A finite-difference Jacobian dR/dz at z; false when not finite or cancelled.
  std::function<bool(const Eigen::VectorXd& z, Eigen::MatrixXd* jacobian)> jacobian;
  std::function<bool()> cancelled;
  Eigen::VectorXd tolerance;   // converged when max_i |R_i| / tolerance_i <= the stage's scale
  Eigen::VectorXd step_limit;  // largest |Δz_i| of one iteration
  Eigen::VectorXd bound;       // |z_i| beyond it: diverged
};

// The Jacobian carried between the solves of one forward flight (reused across wake updates).
struct TrimJacobian {
  Eigen::MatrixXd matrix;
  bool valid = false;
  int computed = 0;      // finite-difference Jacobians so far
  int max_computed = 6;  // refreshes after stagnation stop here (the first is always computed)
};

enum class TrimSolveStatus : int {
  kConverged = 0,
  kMaxIterations = 1,
  kDiverged = 2,   // an iterate left the bounds
  kNonFinite = 3,  // a residual or Jacobian was not finite
  kCancelled = 4,
};

struct TrimSolveOptions {
  TrimSolverMethod method = TrimSolverMethod::kBroyden;
  int max_iterations = 40;       // Broyden or Newton iterations
  double tolerance_scale = 1.0;  // the stage's multiple of the tolerances
};

struct TrimSolveSummary {
  TrimSolveStatus status = TrimSolveStatus::kMaxIterations;
  int iterations = 0;   // Broyden or Newton iterations (not line-search trials)
  std::string message;  // KINSOL's return flag when it stopped for a reason of its own
};

// Solves R(z) = 0 from z. On return z is the iterate whose residual was the last finite one
// evaluated (the carried state is that iterate's). Deterministic.
TrimSolveSummary SolveTrim(const TrimSystem& system, const TrimSolveOptions& options,
                           TrimJacobian* jacobian, Eigen::VectorXd* z);

// max_i |r_i| / tolerance_i.
double TrimMerit(const Eigen::VectorXd& r, const Eigen::VectorXd& tolerance);

}  // namespace rotorstudy::rotor
