// The acoustics of one rotor evaluation (issue 16 item 6): the pipeline's NoiseStage on the
// trimmed standard-fidelity solution of the configuration-2 baseline at the BVI condition —
// section states from the recorded poses, Farassat 1A at the 289 carpet points and the skid
// microphone, BVI band, J_N, NH06–NH17 — by the compact path (fast, standard) and the panel path
// (high, and a check of the compact one). The forward flight is solved once, outside the timing.
#include <benchmark/benchmark.h>

#include "engine/problem/evaluator_factory.h"
#include "engine/problem/rotor/rotor_design_context.h"
#include "engine/problem/rotor/rotor_evaluation_stages.h"
#include "engine/problem/spec/study_spec.h"

namespace rotorstudy::problem {
namespace {

struct Solved {
  ResolvedStudy study;
  RotorEvaluatorOptions options;
  RotorDesignContext design;
  RotorEvaluationState state;
};

// Runs the pipeline up to (not including) the noise stage.
Solved& Baseline() {
  static Solved* solved = [] {
    auto* s = new Solved;
    s->study = ResolveStudy(ParseStudySpec(
        "[study]\nname = \"b\"\nseed = 1\n[problem]\nkind = \"rotor\"\nconfiguration = 2\n"
        "conditions = [\"bvi\"]\n",
        "bench", "."));
    const auto& rotor = dynamic_cast<const RotorEvaluator&>(*s->study.evaluator);
    s->options = rotor.options();
    s->design = BuildRotorDesignContext(rotor.problem(), s->study.named_designs.at("baseline"));
    RotorEvaluationState& st = s->state;
    st.problem = &rotor.problem();
    st.options = &s->options;
    st.fidelity = ResolveRotorFidelity(Fidelity{"standard", {}});
    const Condition& c = s->study.conditions.front();
    st.flight =
        rotor::FlightCondition{c.parameters.at("advance_ratio"),
                               c.parameters.at("flight_path_angle_deg") * 3.14159265358979 / 180.0};
    st.condition_name = c.name;
    for (RotorEvaluationStage stage : {StructureStage, HoverStabilityStage,
                                       CheapConstraintGateStage, ForwardFlightStage, StressStage}) {
      if (stage(s->design, st))
        throw std::runtime_error("the baseline did not reach the noise stage");
    }
    return s;
  }();
  return *solved;
}

void RunNoiseStage(benchmark::State& bench, const char* path, int carpet_points) {
  Solved& s = Baseline();
  s.options.noise.path = path;
  s.options.noise.options.carpet.points_per_side = carpet_points;
  for (auto _ : bench) {
    if (NoiseStage(s.design, s.state)) bench.SkipWithError("the noise stage failed");
    benchmark::DoNotOptimize(s.state.noise->j_n);
  }
  bench.counters["bvispl_max_db"] = s.state.noise->loudest.level_db;
  bench.counters["sources"] = static_cast<double>(s.state.forward_flight.acoustic_sources.size());
}

void BM_NoiseStageCompact(benchmark::State& s) { RunNoiseStage(s, "compact", 17); }
void BM_NoiseStagePanels(benchmark::State& s) { RunNoiseStage(s, "panel", 17); }
// A 2 × 2 carpet: about the microphone alone (plus the section states).
void BM_NoiseStageMicrophoneOnly(benchmark::State& s) { RunNoiseStage(s, "compact", 2); }

BENCHMARK(BM_NoiseStageCompact)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_NoiseStagePanels)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_NoiseStageMicrophoneOnly)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace
}  // namespace rotorstudy::problem

BENCHMARK_MAIN();
