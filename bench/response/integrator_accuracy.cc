// RK4 against CVODE at equal accuracy on the forward flight (issue "SUNDIALS does real work",
// item 2; docs/performance.md "CVODE against RK4 at the high level"). The configuration 1 baseline
// (the regression test's Table 9.1 blade) at the BVI condition, every case at the same level and
// measurement settings, the first case the reference: the error of each case is the largest
// difference of the six 4/rev hub loads (nondimensional, as J_V) relative to the largest of them,
// and of J_V relative to J_V.
//   integrator_accuracy LEVEL "k=v,k=v;k=v;…" [COMMON]
// COMMON (default "wake_tolerance=0,wake_updates=3,trim_tolerance=1e-8,periodicity_tolerance=1e-9")
// is applied to every case before its own settings: a fixed count of wake updates and tight trims,
// so that the cases solve the same discrete problem and differ by their integrator alone.
//   integrator_accuracy revolution LEVEL "rk4=STEP_DEG;adams=RTOL;bdf=RTOL;…" [ds]
// One revolution of the converged LEVEL solution (production integrator and tolerances; its
// periodic state, trim, ONERA switches and wake inflow) integrated again by each case with
// the trim and inflow frozen: the integrator's own error on the loads of a revolution. Samples
// every LEVEL step (RK4 coarser than that: every step); CVODE's atol = rtol / 100. `ds`: the
// dynamic-stall condition (µ = 0.35, level flight) instead of BVI.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "engine/problem/rotor/rotor_evaluation_stages.h"
#include "engine/problem/rotor/rotor_evaluator.h"
#include "engine/rotor/solvers/blade_time_integrator.h"
#include "nlohmann/json.hpp"

namespace {

std::map<std::string, double> Parse(const std::string& text) {
  std::map<std::string, double> out;
  std::istringstream kv(text);
  std::string item;
  while (std::getline(kv, item, ',')) {
    const auto eq = item.find('=');
    if (eq != std::string::npos) out[item.substr(0, eq)] = std::stod(item.substr(eq + 1));
  }
  return out;
}

constexpr double kDeg = 3.14159265358979323846 / 180.0;

int Revolution(const std::string& level, const std::string& cases, bool ds) {
  using namespace rotorstudy;
  problem::RotorEvaluator evaluator(1, rotor::BaselineVariant::kTable9_1);
  problem::RotorEvaluationState state;
  state.problem = &evaluator.problem();
  state.options = &evaluator.options();
  Fidelity fidelity;
  fidelity.level = level;
  state.fidelity = problem::ResolveRotorFidelity(fidelity);
  state.flight = ds ? rotor::FlightCondition{0.35, 0.0} : rotor::FlightCondition{0.15, 6.5 * kDeg};
  state.condition_name = ds ? "ds" : "bvi";
  const problem::RotorDesignContext design = problem::BuildRotorDesignContext(
      evaluator.problem(), evaluator.problem().configuration().Baseline());
  for (auto stage : {problem::StructureStage, problem::HoverStabilityStage,
                     problem::CheapConstraintGateStage, problem::ForwardFlightStage}) {
    if (auto r = stage(design, state)) {
      std::printf("the %s solution failed: %s\n", level.c_str(), r->reason.c_str());
      return 1;
    }
  }
  const rotor::BladeAeroelasticModel& model = *state.model;
  const rotor::ForwardFlightResult& ff = state.forward_flight;
  const rotor::ForwardFlightStart& start = *ff.final_state;
  if (start.inflow == nullptr) {
    std::printf("revolution needs a level with the free wake (standard or high)\n");
    return 2;
  }
  const rotor::RotorParameters& rotor = evaluator.problem().configuration().rotor();
  std::printf("%s solution: %s; stall fraction %.4f, J_V %.6e\n", level.c_str(), ff.message.c_str(),
              ff.stall_fraction, ff.j_v);
  // The solution's revolution: state, controls and flight as the solver's Revolution sets them.
  const int n = model.num_modes();
  std::vector<int> active;
  for (int k = 0; k < n; ++k) {
    if (!model.IsFrozen(k)) active.push_back(k);
  }
  const int na = static_cast<int>(active.size());
  std::vector<double> y0 = start.aero_state;
  for (int i = 0; i < na; ++i) {
    y0[active[i]] = start.iterate(i);
    y0[n + active[i]] = start.iterate(na + i);
  }
  const double alpha = start.iterate(2 * na);
  const rotor::BladeControls controls{start.iterate(2 * na + 1), start.iterate(2 * na + 2),
                                      start.iterate(2 * na + 3)};
  const double gamma = alpha - state.flight.flight_path_angle;
  rotor::FlightInputs flight;
  flight.advance_ratio = state.flight.speed_ratio * std::cos(gamma);
  flight.inflow =
      rotor::InflowModel::WakeTable(start.inflow.get(), state.flight.speed_ratio * std::sin(gamma),
                                    model.omega() * model.radius());
  const double output_deg = state.fidelity.flight.azimuth_step_deg;
  std::vector<double> reference;
  std::printf(
      "| case | load error | J_V error | rhs per revolution | CPU [ms] |\n|---|---|---|---|---|\n");
  std::istringstream all(cases);
  std::string one;
  while (std::getline(all, one, ';')) {
    const auto eq = one.find('=');
    const std::string kind = one.substr(0, eq);
    const double value = std::stod(one.substr(eq + 1));
    rotor::TimeIntegration ti;
    double step_deg = output_deg;
    if (kind == "rk4") {
      step_deg = value;
    } else {
      ti.method = kind == "bdf" ? rotor::TimeIntegratorMethod::kCvodeBdf
                                : rotor::TimeIntegratorMethod::kCvodeAdams;
      ti.relative_tolerance = value;
      ti.absolute_tolerance = value / 100.0;
    }
    const int steps = static_cast<int>(std::lround(360.0 / step_deg));
    const int every = std::max(1, static_cast<int>(std::lround(output_deg / step_deg)));
    std::vector<double> y = y0;
    std::vector<rotor::StallSwitch> switches = start.switches;
    std::vector<rotor::BladeRootLoads> root;
    rotor::BladeTimeIntegrator integrator(model, ti);
    const std::clock_t c0 = std::clock();
    std::string why;
    const bool ok = integrator.Integrate(
        0.0, 360.0 * kDeg / steps, steps, controls, flight, y.data(), switches.data(),
        [&](int s, double, const double*, const rotor::BladeSnapshot& snap) {
          if (s % every == 0) root.push_back(snap.root);
        },
        &why);
    const double ms = 1e3 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    if (!ok) {
      std::printf("| %s | failed: %s | | | %.0f |\n", one.c_str(), why.c_str(), ms);
      continue;
    }
    const rotor::VibratoryHubLoads nd = rotor::Nondimensionalize(
        rotor::HubLoadHarmonics(rotor::HubLoadsFromIdenticalBlades(root, rotor.num_blades),
                                rotor.num_blades),
        rotor::MakeHubLoadScales(rotor.reference_mass_kg_m, model.omega(), model.radius()));
    std::vector<double> v(nd.force_magnitude.begin(), nd.force_magnitude.end());
    v.insert(v.end(), nd.moment_magnitude.begin(), nd.moment_magnitude.end());
    v.push_back(rotor::VibrationObjective(nd));
    if (reference.empty()) reference = v;
    double largest = 0.0, diff = 0.0;
    for (int i = 0; i < 6; ++i) largest = std::max(largest, std::abs(reference[i]));
    for (int i = 0; i < 6; ++i) diff = std::max(diff, std::abs(v[i] - reference[i]));
    std::printf("| %s | %.2e | %.2e | %lld | %.0f |\n", one.c_str(), diff / largest,
                std::abs(v[6] - reference[6]) / reference[6], integrator.rhs_evaluations(), ms);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rotorstudy;
  if (argc >= 4 && std::string(argv[1]) == "revolution") {
    return Revolution(argv[2], argv[3], argc > 4 && std::string(argv[4]) == "ds");
  }
  if (argc < 3) {
    std::fprintf(stderr, "usage: integrator_accuracy LEVEL \"k=v,...;k=v,...\" [COMMON]\n");
    return 2;
  }
  const std::string level = argv[1];
  const std::string common = argc > 3 ? argv[3]
                                      : "wake_tolerance=0,wake_updates=3,trim_tolerance=1e-8,"
                                        "periodicity_tolerance=1e-9";
  problem::RotorEvaluator e(1, rotor::BaselineVariant::kTable9_1);
  Condition c;
  c.name = "bvi";
  c.parameters = {{"advance_ratio", 0.15}, {"flight_path_angle_deg", 6.5}};
  const char* const loads[] = {"f4x", "f4y", "f4z", "m4x", "m4y", "m4z"};
  std::vector<double> reference;
  std::istringstream all(argv[2]);
  std::string one;
  std::printf("| case | load error | J_V error | rhs | revolutions | trim it | CPU [s] | J_V |\n");
  while (std::getline(all, one, ';')) {
    Fidelity f;
    f.level = level;
    f.settings = Parse(common);
    for (const auto& [k, v] : Parse(one)) f.settings[k] = v;
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const EvaluationResult r = e.Evaluate(e.problem().configuration().Baseline(), c, f);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    if (!r.ok()) {
      std::printf("| %s | failed: %s | | | | | %.1f | |\n", one.c_str(), r.reason.c_str(), cpu);
      std::fflush(stdout);
      continue;
    }
    const auto ff = nlohmann::json::parse(r.detail_json)["forward_flight"];
    std::vector<double> v;
    for (const char* n : loads) v.push_back(r.Output(n));
    v.push_back(r.Output("j_v"));
    if (reference.empty()) reference = v;
    double largest = 0.0, diff = 0.0;
    for (int i = 0; i < 6; ++i) largest = std::max(largest, std::abs(reference[i]));
    for (int i = 0; i < 6; ++i) diff = std::max(diff, std::abs(v[i] - reference[i]));
    std::printf("| %s | %.2e | %.2e | %.0f | %.0f | %.0f | %.1f (wall %.1f) | %.8e |\n",
                one.c_str(), diff / largest, std::abs(v[6] - reference[6]) / reference[6],
                ff["rhs_evaluations"].get<double>(), ff["revolutions"].get<double>(),
                r.Output("trim_iterations"), cpu, wall, v[6]);
    std::printf("  loads:");
    for (int i = 0; i < 6; ++i) std::printf(" %.10e", v[i]);
    std::printf("\n");
    std::fflush(stdout);
  }
  return 0;
}
