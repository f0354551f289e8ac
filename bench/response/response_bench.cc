// Cost of the coupled blade model and the analyses built on it (issues 4, 5): one right-hand
// side (RFA + ONERA and quasi-steady), one revolution of RK4, one hover stability analysis.
// Results: docs/performance.md, section "Forward flight and hover stability (issues 4, 5)", and
// for the design context and cheap constraints "The staged rotor evaluation (issue 13)". The
// file also builds against main before issue 13 (without BM_DesignContext/0), for before/after.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "engine/problem/rotor/design_configurations.h"
#include "engine/problem/rotor/rotor_evaluator.h"
#include "engine/problem/rotor/rotor_models.h"
#if __has_include("engine/problem/rotor/rotor_design_context.h")
#include "engine/problem/rotor/rotor_design_context.h"
#endif
#include "engine/rotor/response/blade_integrator.h"
#include "engine/rotor/stability/hover_stability.h"

namespace rotorstudy::rotor {
namespace {

const BladeAnalysis& Baseline() {
  static const BladeAnalysis a = [] {
    const problem::DesignConfiguration config(1, BaselineVariant::kTable9_1);
    auto sections = std::make_shared<const BladeSectionModel>(config.rotor().section_layout);
    return AnalyzeBlade(config.Blade(config.Baseline(), sections));
  }();
  return a;
}

double Chord() { return ReferenceRotor(BaselineVariant::kTable9_1).chord_m; }

AeroelasticOptions Options(bool unsteady, int strips) {
  AeroelasticOptions o;
  o.num_strips = strips;
  if (!unsteady) {
    o.attached_flow = AttachedFlowModel::kQuasiSteady;
    o.dynamic_stall = false;
  }
  return o;
}

void BM_BladeRhs(benchmark::State& state) {
  const BladeAeroelasticModel m(Baseline(), Chord(), Options(state.range(0) != 0, state.range(1)));
  std::vector<double> x(m.StateSize(), 0.0), d(m.StateSize());
  x[0] = 0.2;
  const FlightInputs flight{0.15, InflowModel::Drees(MakeDreesInflow(0.04, 0.15, -0.01))};
  const BladeControls controls{0.12, 0.02, -0.06};
  double psi = 0.0;
  for (auto _ : state) {
    m.Derivative(psi, x.data(), controls, flight, nullptr, d.data());
    psi += 0.01745;
    benchmark::DoNotOptimize(d.data());
  }
}
BENCHMARK(BM_BladeRhs)->Args({1, 20})->Args({0, 20})->Args({0, 12});

void BM_Revolution(benchmark::State& state) {
  const BladeAeroelasticModel m(Baseline(), Chord(), Options(state.range(0) != 0, 20));
  std::vector<double> x(m.StateSize(), 0.0);
  x[0] = 0.2;
  const FlightInputs flight{0.15, InflowModel::Drees(MakeDreesInflow(0.04, 0.15, -0.01))};
  const BladeControls controls{0.12, 0.02, -0.06};
  std::vector<StallSwitch> sw = m.AttachedSwitches();
  BladeIntegrator integ(m);
  const int steps = static_cast<int>(state.range(1));
  for (auto _ : state) {
    integ.Integrate(0.0, 2.0 * std::numbers::pi / steps, steps, controls, flight, x.data(),
                    sw.data());
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_Revolution)->Args({1, 360})->Args({0, 180})->Unit(benchmark::kMillisecond);

void BM_HoverStability(benchmark::State& state) {
  HoverStabilityOptions o;
  if (state.range(0) == 0) o.aerodynamics = StabilityAerodynamics::kQuasiSteady;
  for (auto _ : state) {
    const HoverStabilitySummary s = AnalyzeHoverStability(Baseline(), Chord(), o);
    benchmark::DoNotOptimize(s.stability_margin);
  }
}
BENCHMARK(BM_HoverStability)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// One complete rotor evaluation of the baseline (configuration 1, Table 9.1) at the BVI condition:
// structure, hover stability, trimmed forward flight, stresses and the detail JSON.
void BM_BviEvaluation(benchmark::State& state) {
  static const char* kLevels[3] = {"fast", "standard", "high"};
  problem::RotorEvaluator e(1, BaselineVariant::kTable9_1);
  Condition c;
  c.name = "bvi";
  c.parameters = {{"advance_ratio", 0.15}, {"flight_path_angle_deg", 6.5}};
  const Fidelity f{kLevels[state.range(0)], {}};
  const DesignVector x = e.problem().configuration().Baseline();
  for (auto _ : state) {
    const EvaluationResult r = e.Evaluate(x, c, f);
    if (!r.ok()) state.SkipWithError(r.reason.c_str());
    benchmark::DoNotOptimize(r.outputs.data());
  }
  state.SetLabel(kLevels[state.range(0)]);
}
// The wake–trim fixed point at the standard level by solver (docs/performance.md): 0 damped
// relaxation of the circulation (β = 0.3), 1 KINSOL Anderson on the circulation, 2 KINSOL
// Anderson on circulation and geometry (the default), 3 the version-2 fixed count. Counters: wake
// updates, revolutions, converged J_V, and 1 when the evaluation failed (not converged within the
// budget).
void BM_BviWakeSolver(benchmark::State& state) {
  problem::RotorEvaluator e(static_cast<int>(state.range(1)), state.range(1) == 1
                                                                  ? BaselineVariant::kTable9_1
                                                                  : BaselineVariant::kTable8_1);
  Condition c;
  c.name = "bvi";
  c.parameters = {{"advance_ratio", 0.15}, {"flight_path_angle_deg", 6.5}};
  Fidelity f{"standard", {}};
  if (state.range(0) == 0) {
    f.settings = {{"wake_solver", 0}, {"wake_relaxation", 0.3}};
  } else if (state.range(0) == 1) {
    f.settings = {{"wake_anderson_geometry", 0}};
  } else if (state.range(0) == 3) {  // model version 2: 4 updates, no test, no core growth
    f.settings = {{"wake_tolerance", 0},   {"wake_updates", 4},
                  {"wake_solver", 0},      {"wake_relaxation", 0.3},
                  {"wake_core_growth", 0}, {"wake_geometry_relaxation", 0.5}};
  }
  const DesignVector x = e.problem().configuration().Baseline();
  EvaluationResult r;
  for (auto _ : state) {
    r = e.Evaluate(x, c, f);
    benchmark::DoNotOptimize(r.outputs.data());
  }
  state.counters["failed"] = r.ok() ? 0.0 : 1.0;
  if (r.ok()) {
    state.counters["updates"] = r.Output("wake_updates");
    state.counters["j_v"] = r.Output("j_v");
    state.counters["residual"] = r.Output("wake_residual");
  }
  static const char* kNames[4] = {"relaxation", "anderson-circulation", "anderson-joint",
                                  "version-2"};
  state.SetLabel(kNames[state.range(0)]);
}
BENCHMARK(BM_BviWakeSolver)
    ->ArgsProduct({{0, 1, 2, 3}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The trim solver by level (issue 12; docs/performance.md "KINSOL against Broyden for the
// trim"): /solver (0 Broyden, the default; 1 KINSOL Newton with line search) /level (0 fast, 1
// standard) /configuration (1: Table 9.1 baseline, 2: Table 8.1) /condition (0 BVI, 1 DS).
// Counters: trim iterations, converged J_V, and 1 when the evaluation failed.
void BM_TrimSolver(benchmark::State& state) {
  const int config = static_cast<int>(state.range(2));
  problem::RotorEvaluator e(config,
                            config == 1 ? BaselineVariant::kTable9_1 : BaselineVariant::kTable8_1);
  const bool ds = state.range(3) == 1;
  Condition c;
  c.name = ds ? "ds" : "bvi";
  c.parameters = {{"advance_ratio", ds ? 0.35 : 0.15}, {"flight_path_angle_deg", ds ? 0.0 : 6.5}};
  const Fidelity f{state.range(1) == 0 ? "fast" : "standard",
                   {{"trim_solver", static_cast<double>(state.range(0))}}};
  const DesignVector x = e.problem().configuration().Baseline();
  EvaluationResult r;
  for (auto _ : state) {
    r = e.Evaluate(x, c, f);
    benchmark::DoNotOptimize(r.outputs.data());
  }
  state.counters["failed"] = r.ok() ? 0.0 : 1.0;
  if (r.ok()) {
    state.counters["trim_it"] = r.Output("trim_iterations");
    state.counters["j_v"] = r.Output("j_v");
  }
  state.SetLabel(state.range(0) == 0 ? "broyden" : "kinsol");
}
BENCHMARK(BM_TrimSolver)->ArgsProduct({{0, 1}, {0}, {1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrimSolver)
    ->ArgsProduct({{0, 1}, {1}, {1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The per-design context of the staged evaluator (issue 13; docs/performance.md): /0 builds it
// (spanwise design, sections at the reference-axis stations, offset, beam FE and modes), /1 does
// what main's Evaluate did for the same results before its hover stability — the structural
// evaluation, then the reference-axis offset twice (once for the stability, once for the forward
// flight), each from its own spanwise design and section analyses. Configuration 1 baseline.
void BM_DesignContext(benchmark::State& state) {
  problem::RotorEvaluator e(1, BaselineVariant::kTable9_1);
  const DesignVector x = e.problem().configuration().Baseline();
  for (auto _ : state) {
#if __has_include("engine/problem/rotor/rotor_design_context.h")
    if (state.range(0) == 0) {
      const problem::RotorDesignContext c = problem::BuildRotorDesignContext(e.problem(), x);
      benchmark::DoNotOptimize(c.structure.blade_mass_kg);
      continue;
    }
#endif
    const problem::StructuralOutputs s = e.problem().Evaluate(x);
    const auto stability_offset = problem::ReferenceAxisOffset(e.problem().configuration(), x);
    const auto flight_offset = problem::ReferenceAxisOffset(e.problem().configuration(), x);
    benchmark::DoNotOptimize(s.blade_mass_kg);
    benchmark::DoNotOptimize(stability_offset(0.5) + flight_offset(0.5));
  }
  state.SetLabel(state.range(0) == 0 ? "context" : "main's sequence");
}
BENCHMARK(BM_DesignContext)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The cheap constraints EGO screens a batch with: the structural margins and the hover
// stability margin of configuration 1's baseline (RotorEvaluator::CheapConstraintValues).
void BM_CheapConstraintValues(benchmark::State& state) {
  problem::RotorEvaluator e(1, BaselineVariant::kTable9_1);
  const DesignVector x = e.problem().configuration().Baseline();
  for (auto _ : state) {
    const std::vector<double> v = e.CheapConstraintValues(x);
    benchmark::DoNotOptimize(v.data());
  }
}
BENCHMARK(BM_CheapConstraintValues)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_BviEvaluation)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BviEvaluation)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_BviEvaluation)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace rotorstudy::rotor

BENCHMARK_MAIN();
