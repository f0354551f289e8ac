// The analytic benchmarks as Evaluators (engine/core/evaluator.h), by name: a registry that
// builds them and describes their dimensions, domains and known optima or Pareto fronts.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/core/evaluator.h"

namespace rotorstudy::problem {

// What a study or a test needs to know about a benchmark without building it.
struct BenchmarkInfo {
  std::string name;         // registry name, e.g. "branin"
  std::string description;  // one line with the reference
  int objectives = 1;       // 1: output "f"; m > 1: outputs "f1" .. "fm" (the default count)
  int default_dimension = 2;
  int min_dimension = 2;
  int max_dimension = 2;  // == min_dimension for fixed-dimension functions
  // Known global minimizers at default_dimension (published values, rounded as published), in
  // the variables' units; empty for multi-objective functions. KnownMinimizers gives them for any
  // dimension.
  std::vector<std::vector<double>> optima;
  // The global minimum value (at every dimension); NaN for multi-objective functions.
  double optimum_value = 0.0;
  // Multi-objective functions: the analytic Pareto front f2(f1) for f1 in [0, 1]; else null.
  double (*pareto_front)(double f1) = nullptr;
  // Functions scalable in the number of objectives (dtlz2): its range; else both = objectives.
  int min_objectives = 1;
  int max_objectives = 1;
};

// Registry names in a fixed order: branin, goldstein-price, hartmann3, hartmann6, ishigami,
// rosenbrock, zdt1, zdt2, dtlz2.
std::vector<std::string> BenchmarkNames();

// Throws SpecError listing the valid names when `name` is unknown.
const BenchmarkInfo& FindBenchmarkInfo(const std::string& name);

// Known global minimizers of `name` at `dimension` (0 = default); empty for multi-objective
// functions. Throws SpecError like MakeBenchmarkEvaluator.
std::vector<std::vector<double>> KnownMinimizers(const std::string& name, int dimension = 0);

// The benchmark `name` at `dimension` (0 = its default dimension). Throws SpecError (listing the
// valid names, or stating the allowed dimensions) for an unknown name or an invalid dimension.
//
// Contract of the evaluator:
//   Identity()  "benchmark:<name>:v1", or "benchmark:<name>:d=<d>:v1" for functions whose
//               dimension varies (rosenbrock, zdt1, zdt2).
//   Space()     variables x1..xd with the function's standard bounds, units "-".
//   Outputs()   {"f"} or {"f1", "f2"}, units "-".
//   Evaluate()  EvaluationResult::Ok with the outputs in order. Benchmarks have no operating
//               conditions or fidelity levels: a condition other than "default" without
//               parameters, a fidelity other than "default" without settings, a value outside
//               the bounds (beyond 1e-9 of the range) or not finite give Outcome::kFailed with the
//               reason (recorded, so a misconfigured study is visible); a vector of the wrong
//               length throws InputError.
//
// `objectives` (0 = the default) chooses the number of objectives of dtlz2 (2 to 10, dimension
// at least objectives); for the other functions it must be 0 or their own count.
std::unique_ptr<Evaluator> MakeBenchmarkEvaluator(const std::string& name, int dimension = 0,
                                                  int objectives = 0);

}  // namespace rotorstudy::problem
