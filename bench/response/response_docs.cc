// Numbers and figures of docs/physics.md §3–4 (hover stability, forward flight): App. B RFA vs
// quasi-steady table, root-locus plot, convergence of the hub loads with the azimuth step and the
// wake resolution, shooting against time marching, and the evaluation plots of the baseline.
// Usage: response_docs OUTPUT_DIR [section…] with sections appb, locus, steps, wake, marching,
// plots (default: all).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include "cli/blade_stability.h"
#include "cli/eval_plots.h"
#include "engine/problem/evaluator_factory.h"
#include "engine/problem/rotor/design_configurations.h"
#include "engine/problem/rotor/rotor_evaluator.h"
#include "engine/rotor/response/blade_integrator.h"
#include "engine/rotor/response/forward_flight.h"
#include "engine/rotor/stability/hover_stability.h"
#include "nlohmann/json.hpp"

namespace rotorstudy {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

rotor::BladeAnalysis Baseline(rotor::BaselineVariant variant) {
  const problem::DesignConfiguration config(1, variant);
  auto sections = std::make_shared<const rotor::BladeSectionModel>(config.rotor().section_layout);
  return rotor::AnalyzeBlade(config.Blade(config.Baseline(), sections));
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void AppendixB() {
  const rotor::BladeAnalysis a = Baseline(rotor::BaselineVariant::kTable8_1);
  const double chord = rotor::ReferenceRotor(rotor::BaselineVariant::kTable8_1).chord_m;
  // Variants of the RFA against the incompressible quasi-steady model: as used (Jones lags,
  // gain 1/β, poles γβ²), Prandtl–Glauert on the gain only, the Beddoes–Leishman lag set, no
  // compressibility (the unsteady effect alone), and the quasi-steady model with the 1/β gain
  // (the compressibility effect alone).
  rotor::HoverStabilityOptions qs;
  qs.aerodynamics = rotor::StabilityAerodynamics::kQuasiSteady;
  struct Variant {
    const char* name;
    rotor::AeroelasticOptions model;
  };
  rotor::HoverStabilityOptions rfa;
  std::vector<Variant> variants;
  variants.push_back({"RFA (as used)", rotor::StabilityModelOptions(rfa)});
  variants.push_back({"RFA, PG gain only", rotor::StabilityModelOptions(rfa)});
  variants.back().model.mach_scaled_lags = false;
  variants.push_back({"RFA, Beddoes-Leishman lags", rotor::StabilityModelOptions(rfa)});
  variants.back().model.rfa_lag_set = rotor::RfaLagSet::kBeddoesLeishman;
  variants.push_back({"RFA, incompressible", rotor::StabilityModelOptions(rfa)});
  variants.back().model.prandtl_glauert = false;
  variants.push_back({"QS with PG", rotor::StabilityModelOptions(qs)});
  variants.back().model.prandtl_glauert = true;
  std::vector<double> sweep;
  for (int i = 1; i <= 10; ++i) sweep.push_back(0.01 * i);
  const rotor::BladeAeroelasticModel m_qs(a, chord, rotor::StabilityModelOptions(qs));
  const auto lq = rotor::HoverRootLocus(m_qs, qs, sweep);
  const char* modes[] = {"l1", "l2", "f1", "f2", "t1", "t2"};
  std::vector<std::vector<rotor::RootLocusPoint>> loci;
  for (const Variant& v : variants) {
    const rotor::BladeAeroelasticModel m(a, chord, v.model);
    loci.push_back(rotor::HoverRootLocus(m, rfa, sweep));
  }
  for (std::size_t k = 0; k < variants.size(); ++k) {
    std::printf("\nApp. B: (%s − QS)/QS in %%, re / im\n| C_T/sigma |", variants[k].name);
    for (const char* m : modes) std::printf(" %s re | %s im |", m, m);
    std::printf("\n");
    for (std::size_t i = 0; i < sweep.size(); ++i) {
      std::printf("| %.2f |", sweep[i]);
      for (const char* m : modes) {
        const auto q = lq[i].summary.Find(m)->eigenvalue;
        const auto r = loci[k][i].summary.Find(m)->eigenvalue;
        std::printf(" %.1f | %.2f |", 100 * (r.real() / q.real() - 1),
                    100 * (r.imag() / q.imag() - 1));
      }
      std::printf("\n");
    }
  }
  std::printf("\nbaseline eigenvalues at C_T/sigma = 0.07 (RFA as used | QS)\n");
  for (const char* m : {"f1", "f2", "f3", "l1", "l2", "t1", "t2", "a1"}) {
    const auto r = loci[0][6].summary.Find(m)->eigenvalue;
    const auto q = lq[6].summary.Find(m)->eigenvalue;
    std::printf("| %s | %.4f %+.4fi | %.4f %+.4fi |\n", m, r.real(), r.imag(), q.real(), q.imag());
  }
  std::printf("collective at C_T/sigma = 0.07: RFA %.3f deg, QS %.3f deg\n",
              loci[0][6].summary.equilibrium.collective_rad / kDeg,
              lq[6].summary.equilibrium.collective_rad / kDeg);
}

void Locus(const std::string& dir) {
  const std::string spec = (std::filesystem::path(dir) / "locus_spec.toml").string();
  std::ofstream(spec) << "[study]\nname = \"docs\"\nseed = 1\n[problem]\nkind = \"rotor\"\n"
                         "configuration = 1\nvariant = \"table8.1\"\n";
  cli::BladeStabilityArgs args;
  args.spec_path = spec;
  args.ct = "0.01:0.10:0.01";
  args.plot_path = (std::filesystem::path(dir) / "hover_root_locus.svg").string();
  cli::RunBladeStability(args, std::cout);
  std::filesystem::remove(spec);
}

rotor::ForwardFlightResult Solve(const rotor::BladeAnalysis& a, const rotor::AeroelasticOptions& o,
                                 const rotor::ForwardFlightOptions& f, double mu, double fp,
                                 double* seconds) {
  const rotor::RotorParameters rotor = rotor::ReferenceRotor(rotor::BaselineVariant::kTable9_1);
  const rotor::BladeAeroelasticModel m(a, rotor.chord_m, o);
  const auto t0 = std::chrono::steady_clock::now();
  rotor::ForwardFlightResult r =
      rotor::SolveForwardFlight(m, 4, rotor.reference_mass_kg_m, {mu, fp * kDeg}, {}, f);
  *seconds = Seconds(t0);
  return r;
}

void PrintLoads(const char* label, const rotor::ForwardFlightResult& r, double s) {
  const auto& v = r.vibratory_nd;
  std::printf("| %s | %.3e | %.3e | %.3e | %.3e | %.3e | %.3e | %.4e | %.1f | %d | %.2f |\n", label,
              v.force_magnitude[0], v.force_magnitude[1], v.force_magnitude[2],
              v.moment_magnitude[0], v.moment_magnitude[1], v.moment_magnitude[2], r.j_v,
              r.power_w / 1e3, r.iterations, s);
}

void Steps() {
  const rotor::BladeAnalysis a = Baseline(rotor::BaselineVariant::kTable9_1);
  std::printf(
      "BVI, Drees inflow, RFA + ONERA: azimuth step\n| step | F4X | F4Y | F4Z | M4X | M4Y "
      "| M4Z | J_V | P [kW] | iterations | s |\n");
  for (double step : {2.5, 1.25, 1.0, 0.5}) {
    rotor::ForwardFlightOptions f;
    f.azimuth_step_deg = step;
    f.jacobian_azimuth_step_deg = std::max(step, 5.0);
    double s = 0.0;
    const auto r = Solve(a, {}, f, 0.15, 6.5, &s);
    PrintLoads(std::to_string(step).c_str(), r, s);
  }
}

void Wake() {
  const rotor::BladeAnalysis a = Baseline(rotor::BaselineVariant::kTable9_1);
  std::printf(
      "BVI, free wake, RFA + ONERA, 1 deg: wake resolution\n| wake | F4X | F4Y | F4Z | M4X "
      "| M4Y | M4Z | J_V | P [kW] | iterations | s |\n");
  struct Case {
    double step;
    int updates, sweeps;
    double revs;
  };
  std::vector<Case> cases = {Case{15, 3, 1, 3}, Case{10, 3, 1, 3}, Case{10, 6, 2, 3},
                             Case{5, 3, 1, 3}, Case{5, 4, 2, 3}};
  if (const char* env = std::getenv("WAKE_CASES")) {
    cases.clear();
    std::istringstream in(env);
    Case c;
    char sep;
    while (in >> c.step >> sep >> c.updates >> sep >> c.sweeps >> sep >> c.revs) {
      cases.push_back(c);
      in >> sep;
    }
  }
  for (const Case c : cases) {
    rotor::ForwardFlightOptions f;
    f.inflow = rotor::ForwardInflow::kFreeWake;
    f.wake.azimuth_step_deg = c.step;
    f.wake.wake_revolutions = c.revs;
    f.wake_updates = c.updates;
    f.relaxation_sweeps = c.sweeps;
    double s = 0.0;
    const auto r = Solve(a, {}, f, 0.15, 6.5, &s);
    const std::string label = std::to_string(static_cast<int>(c.step)) + " deg, " +
                              std::to_string(c.updates) + "x" + std::to_string(c.sweeps);
    PrintLoads(label.c_str(), r, s);
  }
  std::printf("DS (mu = 0.35, level)\n");
  for (int wake = 0; wake < 2; ++wake) {
    rotor::ForwardFlightOptions f;
    if (wake) f.inflow = rotor::ForwardInflow::kFreeWake;
    double s = 0.0;
    const auto r = Solve(a, {}, f, 0.35, 0.0, &s);
    PrintLoads(wake ? "DS free wake 10 deg" : "DS Drees", r, s);
    std::printf("  %s\n", r.message.c_str());
  }
}

// Time marching at the converged trim from rest: revolutions until |y(2π) − y(0)| < 1e-5.
void Marching() {
  const rotor::BladeAnalysis a = Baseline(rotor::BaselineVariant::kTable9_1);
  const rotor::RotorParameters rp = rotor::ReferenceRotor(rotor::BaselineVariant::kTable9_1);
  rotor::AeroelasticOptions o;
  const rotor::BladeAeroelasticModel m(a, rp.chord_m, o);
  rotor::ForwardFlightOptions f;
  const auto t0 = std::chrono::steady_clock::now();
  const rotor::ForwardFlightResult r =
      rotor::SolveForwardFlight(m, 4, rp.reference_mass_kg_m, {0.15, 6.5 * kDeg}, {}, f);
  std::printf("shooting + trim: %d revolutions, %.2f s (%s)\n", r.revolutions, Seconds(t0),
              r.message.c_str());
  const double gamma = r.trim.shaft_angle - 6.5 * kDeg;
  const double mu = 0.15 * std::cos(gamma), lc = 0.15 * std::sin(gamma);
  const double vt = m.omega() * m.radius();
  const double ct = r.thrust_coefficient;
  const rotor::DreesInflowSolution d = rotor::SolveDreesInflow(ct, mu, lc);
  const rotor::FlightInputs flight{mu, rotor::InflowModel::Drees(d.inflow)};
  (void)vt;
  const rotor::BladeControls c{r.trim.collective, r.trim.cyclic_cos, r.trim.cyclic_sin};
  std::vector<double> x(m.StateSize(), 0.0);
  std::vector<rotor::StallSwitch> sw = m.AttachedSwitches();
  rotor::BladeIntegrator integ(m);
  const auto t1 = std::chrono::steady_clock::now();
  for (int rev = 1; rev <= 400; ++rev) {
    std::vector<double> start(x.begin(), x.begin() + 16);
    integ.Integrate(0.0, std::numbers::pi / 180.0, 360, c, flight, x.data(), sw.data());
    double res = 0.0;
    for (int k = 0; k < 16; ++k) res = std::max(res, std::abs(x[k] - start[k]));
    if (rev % 20 == 0 || res < 1e-5) {
      std::printf("time marching: revolution %d residual %.3e (%.2f s)\n", rev, res, Seconds(t1));
    }
    if (res < 1e-5) break;
  }
}

void Plots(const std::string& dir) {
  problem::RotorEvaluator e(1, rotor::BaselineVariant::kTable9_1);
  Condition c;
  c.name = "bvi";
  c.parameters = {{"advance_ratio", 0.15}, {"flight_path_angle_deg", 6.5}};
  const EvaluationResult r =
      e.Evaluate(e.problem().configuration().Baseline(), c, Fidelity{"standard", {}});
  const auto files = cli::WriteEvaluationPlots(r.detail_json, dir, "Baseline, BVI, standard");
  for (const auto& f : files) {
    const std::filesystem::path p(f);
    std::filesystem::rename(p, p.parent_path() / ("bvi_" + p.filename().string()));
    std::printf("wrote %s\n", (p.parent_path() / ("bvi_" + p.filename().string())).c_str());
  }
}

// The evaluator's outputs for the baseline (configuration 1, Table 9.1) at both conditions and
// the three fidelity levels.
void Levels() {
  problem::RotorEvaluator e(1, rotor::BaselineVariant::kTable9_1);
  std::printf(
      "| condition | level | F4X | F4Y | F4Z | M4X | M4Y | M4Z | J_V | J_P [kW] | alpha | "
      "theta0 | theta1c | theta1s | margin_stress | stability_margin | s |\n");
  for (const auto& [name, mu, fp] : {std::tuple{"bvi", 0.15, 6.5}, std::tuple{"ds", 0.35, 0.0}}) {
    Condition c;
    c.name = name;
    c.parameters = {{"advance_ratio", mu}, {"flight_path_angle_deg", fp}};
    for (const char* level : {"fast", "standard", "high"}) {
      const auto t0 = std::chrono::steady_clock::now();
      const EvaluationResult r =
          e.Evaluate(e.problem().configuration().Baseline(), c, Fidelity{level, {}});
      const double s = Seconds(t0);
      if (!r.ok()) {
        std::printf("| %s | %s | failed: %s |\n", name, level, r.reason.c_str());
        continue;
      }
      std::printf(
          "| %s | %s | %.3e | %.3e | %.3e | %.3e | %.3e | %.3e | %.4e | %.1f | %.2f | %.2f | "
          "%.2f | %.2f | %+.3f | %+.5f | %.2f |\n",
          name, level, r.Output("f4x"), r.Output("f4y"), r.Output("f4z"), r.Output("m4x"),
          r.Output("m4y"), r.Output("m4z"), r.Output("j_v"), r.Output("j_p") / 1e3,
          r.Output("trim_alpha_deg"), r.Output("trim_collective_deg"),
          r.Output("trim_cyclic_cos_deg"), r.Output("trim_cyclic_sin_deg"),
          r.Output("margin_stress"), r.Output("stability_margin"), s);
    }
  }
}

}  // namespace
}  // namespace rotorstudy

namespace rotorstudy {
// The wake–trim fixed point, update by update (docs/physics.md §4.4). Environment:
// FP_CONFIG (1: Table 9.1 variant, 2: Table 8.1), FP_LEVEL (standard), FP_DESIGN ("baseline" or
// "i=value,…" changes of the baseline), FP_CASES ("k=v,k=v;k=v…", fidelity settings per case),
// FP_CONDITION (bvi | ds). FP_SPEC (a study spec) instead of FP_CONFIG: its evaluator (flaps,
// noise, configuration), its first condition and FP_DESIGN as `eval --design/--point` reads it.
void FixedPoint() {
  const int config = std::getenv("FP_CONFIG") ? std::atoi(std::getenv("FP_CONFIG")) : 1;
  const std::string level = std::getenv("FP_LEVEL") ? std::getenv("FP_LEVEL") : "standard";
  const std::string cases = std::getenv("FP_CASES") ? std::getenv("FP_CASES") : "";
  const std::string design = std::getenv("FP_DESIGN") ? std::getenv("FP_DESIGN") : "baseline";
  const bool ds = std::getenv("FP_CONDITION") && std::string(std::getenv("FP_CONDITION")) == "ds";
  problem::RotorEvaluator rotor_e(
      config, config == 1 ? rotor::BaselineVariant::kTable9_1 : rotor::BaselineVariant::kTable8_1);
  Evaluator* evaluator = &rotor_e;
  std::vector<double> x = rotor_e.problem().configuration().Baseline().values();
  problem::ResolvedStudy study;
  const char* spec = std::getenv("FP_SPEC");
  if (spec != nullptr) {
    study = problem::ResolveStudy(problem::LoadStudySpec(spec));
    evaluator = study.evaluator.get();
    x = problem::ParseDesign(study, design).values();
  } else if (design != "baseline") {
    std::istringstream in(design);
    std::string item;
    while (std::getline(in, item, ',')) {
      const auto eq = item.find('=');
      x[std::stoi(item.substr(0, eq))] = std::stod(item.substr(eq + 1));
    }
  }
  Condition c;
  c.name = ds ? "ds" : "bvi";
  c.parameters = {{"advance_ratio", ds ? 0.35 : 0.15}, {"flight_path_angle_deg", ds ? 0.0 : 6.5}};
  if (spec != nullptr) c = study.conditions.front();
  std::istringstream all(cases);
  std::string one;
  do {
    std::getline(all, one, ';');
    Fidelity f;
    f.level = level;
    std::istringstream kv(one);
    std::string item;
    while (std::getline(kv, item, ',')) {
      const auto eq = item.find('=');
      if (eq != std::string::npos) f.settings[item.substr(0, eq)] = std::stod(item.substr(eq + 1));
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const EvaluationResult r = evaluator->Evaluate(DesignVector(x), c, f);
    const double s = Seconds(t0);
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    std::printf("case config %d %s [%s] design %s: %s, %.2f s (cpu %.2f s)\n", config,
                level.c_str(), one.c_str(), design.c_str(), r.ok() ? "ok" : r.reason.c_str(), s,
                cpu);
    const auto detail = nlohmann::json::parse(r.detail_json.empty() ? "{}" : r.detail_json);
    std::printf(
        "| update | residual | geometry rms [m] | trim it | F4X | F4Y | F4Z | M4X | M4Y | M4Z | "
        "J_V "
        "| P [kW] | F4Z/max |\n");
    if (detail.contains("forward_flight") && detail["forward_flight"].contains("wake_history")) {
      for (const auto& w : detail["forward_flight"]["wake_history"]) {
        const double fx = w["f4x"], fy = w["f4y"], fz = w["f4z"];
        std::printf(
            "| %d%s | %.2e (max %.2e at %d,%d) | %.2e | %d | %.3e | %.3e | %.3e | %.3e | %.3e | "
            "%.3e | %.3e | %.1f | "
            "%.2f |\n",
            w["update"].get<int>(), w["full_tolerance"].get<bool>() ? "" : "*",
            w["circulation_residual"].get<double>(), w["circulation_max"].get<double>(),
            w["residual_at"][0].get<int>(), w["residual_at"][1].get<int>(),
            w["geometry_rms_m"].get<double>(), w["trim_iterations"].get<int>(), fx, fy, fz,
            w["m4x"].get<double>(), w["m4y"].get<double>(), w["m4z"].get<double>(),
            w["j_v"].get<double>(), w["j_p"].get<double>() / 1e3, fz / std::max(fx, fy));
      }
    }
    if (r.ok() && r.Output("forward_flight_evaluated") > 0.5) {
      const auto& ff = detail["forward_flight"];
      std::printf(
          "final: j_v %.6e f4z_ratio %.3f updates %.0f residual %.2e revolutions %d trim "
          "iterations %d jacobians %d rhs %lld stop %s\n",
          r.Output("j_v"), r.Output("f4z_ratio"), r.Output("wake_updates"),
          r.Output("wake_residual"), ff["revolutions"].get<int>(), ff["iterations"].get<int>(),
          ff["jacobians"].get<int>(), ff["rhs_evaluations"].get<long long>(),
          ff["wake_stop"].get<std::string>().c_str());
    }
    std::fflush(stdout);
  } while (!all.eof());
}
}  // namespace rotorstudy

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: response_docs OUTPUT_DIR [appb|locus|steps|wake|marching|plots]\n");
    return 2;
  }
  const std::string dir = argv[1];
  std::filesystem::create_directories(dir);
  std::set<std::string> sections;
  for (int i = 2; i < argc; ++i) sections.insert(argv[i]);
  auto want = [&](const char* s) { return sections.empty() || sections.count(s) > 0; };
  if (want("appb")) rotorstudy::AppendixB();
  if (want("locus")) rotorstudy::Locus(dir);
  if (want("steps")) rotorstudy::Steps();
  if (want("wake")) rotorstudy::Wake();
  if (want("marching")) rotorstudy::Marching();
  if (want("plots")) rotorstudy::Plots(dir);
  if (want("levels")) rotorstudy::Levels();
  if (sections.count("fixedpoint")) rotorstudy::FixedPoint();
  return 0;
}
