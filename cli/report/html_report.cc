// The HTML study report; see html_report.h.
#include "cli/report/html_report.h"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli/blade_modes.h"
#include "cli/eval_plots.h"
#include "cli/hhc_plots.h"
#include "cli/noise_plots.h"
#include "cli/pareto_plot.h"
#include "cli/report/convergence_plot.h"
#include "cli/report/parallel_coordinates.h"
#include "cli/report/report_format.h"
#include "cli/report/sobol_chart.h"
#include "cli/svg_plot.h"
#include "engine/core/errors.h"

namespace rotorstudy::cli {
namespace {

const char* kStyle = R"CSS(
body { font-family: Helvetica, Arial, sans-serif; margin: 0 2em 3em 2em; color: #222; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ccc; margin-top: 1.6em; }
nav a { margin-right: 1em; } .muted { color: #666; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 13px; }
th, td { border: 1px solid #ddd; padding: 2px 8px; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
th { background: #f3f3f3; } tr.filtered { opacity: 0.3; }
pre { background: #f7f7f7; padding: 0.6em; overflow-x: auto; font-size: 12px; }
.plot { overflow-x: auto; margin: 0.5em 0; } .pc-line.filtered { display: none; }
.pc-brush { fill: rgba(30, 120, 200, 0.25); stroke: #1e78c8; }
)CSS";

struct Section {
  std::string id, title;
  std::function<std::string(const app::StudyReport&)> body;
};

std::string Row(const std::vector<std::string>& cells, bool header = false) {
  std::string out = "<tr>";
  for (const auto& c : cells) out += (header ? "<th>" : "<td>") + c + (header ? "</th>" : "</td>");
  return out + "</tr>\n";
}
std::string Num(double v) { return fmt::format("<span class=\"num\">{}</span>", ShortNumber(v)); }
std::string Plot(const std::string& svg) { return "<div class=\"plot\">" + svg + "</div>\n"; }
std::string Missing(const std::string& why) {
  return "<p class=\"muted missing\">" + Escape(why) + "</p>\n";
}

std::string Summary(const app::StudyReport& r) {
  const store::StudyRecord& s = r.status.study;
  std::string h = "<table class=\"summary\">\n";
  h += Row({"kind", Escape(s.kind)});
  h += Row({"description", Escape(s.description)});
  h += Row({"seed", fmt::format("{}", s.seed)});
  h += Row({"fidelity", Escape(s.fidelity)});
  h += Row({"evaluator identity", "<code>" + Escape(s.evaluator_identity) + "</code>"});
  std::string conditions;
  for (const auto& c : s.conditions)
    conditions += (conditions.empty() ? "" : ", ") + Escape(c.condition.name);
  h += Row({"conditions", conditions});
  h += Row({"spec file", Escape(s.spec_path)});
  h += "</table>\n<h3>Design variables</h3>\n<table class=\"variables\">\n";
  h += Row({"name", "lower", "upper", "units", "description"}, true);
  for (const auto& v : s.space.variables()) {
    h += Row({Escape(v.name), Num(v.lower), Num(v.upper), Escape(v.units.empty() ? "-" : v.units),
              Escape(v.description)});
  }
  h += "</table>\n<h3>Outputs</h3>\n<table class=\"outputs\">\n";
  h += Row({"name", "role", "units", "description"}, true);
  for (const auto& o : s.outputs) {
    h += Row({Escape(o.spec.name), Escape(o.role),
              Escape(o.spec.units.empty() ? "-" : o.spec.units), Escape(o.spec.description)});
  }
  h += "</table>\n<details><summary>study spec</summary><pre>" + Escape(s.spec_text) +
       "</pre></details>\n";
  return h;
}

std::string Progress(const app::StudyReport& r) {
  const app::StudyStatus& st = r.status;
  std::string h = "<table class=\"progress\">\n";
  h += Row({"total", "queued", "running", "done", "failed", "cancelled", "cached"}, true);
  h += Row({fmt::format("{}", st.total), fmt::format("{}", st.queued),
            fmt::format("{}", st.running), fmt::format("{}", st.done), fmt::format("{}", st.failed),
            fmt::format("{}", st.cancelled), fmt::format("{}", st.cached)});
  h += "</table>\n";
  if (st.rate_per_s > 0.0) {
    h += fmt::format("<p>{:.3g} evaluations/s over the last {:.0f} s{}</p>\n", st.rate_per_s,
                     st.window_s,
                     st.eta_s >= 0.0 ? fmt::format(", about {:.0f} s left", st.eta_s) : "");
  }
  if (st.mean_wall_time_s > 0.0) {
    h += fmt::format("<p>mean wall time per evaluation {:.3g} s</p>\n", st.mean_wall_time_s);
  }
  h += "<h3>Failures by reason</h3>\n";
  if (st.failures.empty()) return h + Missing("no failed evaluation");
  h += "<table class=\"failures\">\n" + Row({"count", "reason"}, true);
  for (const auto& f : st.failures) h += Row({fmt::format("{}", f.count), Escape(f.reason)});
  return h + "</table>\n";
}

std::string Best(const app::StudyReport& r) {
  const store::StudyRecord& s = r.status.study;
  if (r.best.empty()) {
    return Missing(r.best_objective.empty() ? "the study has no objective"
                                            : "no feasible evaluation yet");
  }
  std::string h = fmt::format(
      "<p>ranked by <b>{}</b>; dimmed rows are outside the "
      "parallel-coordinates selection</p>\n<table class=\"best\">\n",
      Escape(r.best_objective));
  std::vector<std::string> head = {"evaluation", "origin", "condition"};
  for (const auto& v : s.space.variables()) head.push_back(Escape(WithUnits(v.name, v.units)));
  for (const auto& o : s.outputs) {
    if (o.role != "output") head.push_back(Escape(WithUnits(o.spec.name, o.spec.units)));
  }
  h += Row(head, true);
  for (int i : r.best) {
    const store::ReportEvaluationRow& e = r.evaluations[static_cast<std::size_t>(i)];
    std::vector<std::string> cells = {fmt::format("{}", e.evaluation_id), Escape(e.origin),
                                      Escape(e.condition)};
    for (double x : e.x) cells.push_back(Num(x));
    for (std::size_t k = 0; k < s.outputs.size(); ++k) {
      if (s.outputs[k].role != "output") cells.push_back(Num(e.values[k]));
    }
    std::string row = Row(cells);
    row.replace(0, 4, fmt::format("<tr data-evaluation=\"{}\">", e.evaluation_id));
    h += row;
  }
  return h + "</table>\n";
}

std::string Ego(const app::StudyReport& r) {
  if (r.ego.runs.empty()) return Missing("the study has no EGO run");
  std::string h = "<table class=\"ego-runs\">\n" +
                  Row({"run", "state", "stop reason", "iterations", "best (last)"}, true);
  for (const auto& run : r.ego.runs) {
    const double last = run.points.empty() ? NAN : run.points.back().best;
    h += Row({fmt::format("{}", run.ordinal), Escape(run.state), Escape(run.stop_reason),
              fmt::format("{}", run.points.empty() ? 0 : run.points.size() - 1),
              Num(last) + " " + Escape(run.value_label)});
  }
  h += "</table>\n";
  return h + Plot(RenderConvergenceSvg(r.ego, "report-convergence"));
}

std::string Parallel(const app::StudyReport& r) {
  return "<p id=\"pc-count\"></p>\n" + Plot(RenderParallelCoordinatesSvg(r));
}

std::string Pareto(const app::StudyReport& r) {
  if (!r.pareto) return Missing("no Pareto front: " + r.pareto_message);
  return Plot(RenderSvg(ParetoFrontPlot(*r.pareto))) +
         fmt::format("<p>{} designs on the front; hypervolume {} ({} reference point)</p>\n",
                     r.pareto->set.members.size(), ShortNumber(r.pareto->set.hypervolume),
                     Escape(r.pareto->reference_rule));
}

std::string Fits(const app::StudyReport& r) {
  if (r.fits.empty()) return Missing("no surrogate fit recorded (rotorstudy fit NAME …)");
  std::string h =
      "<table class=\"fits\">\n" +
      Row({"fit", "response", "surrogate", "kind", "condition", "n_train", "LOO mean error",
           "LOO max error", "LOO RMSE", "LOO R²", "test mean error", "test max error", "test R²"},
          true);
  for (const auto& f : r.fits) {
    h += Row({fmt::format("{}", f.id), Escape(f.response), Escape(f.surrogate),
              Escape(ToString(f.kind)), Escape(f.condition), fmt::format("{}", f.n_train),
              Num(f.loo.average), Num(f.loo.maximum), Num(f.loo.rmse), Num(f.loo.r_squared),
              Num(f.test.average), Num(f.test.maximum), Num(f.test.r_squared)});
  }
  return h +
         "</table>\n<p class=\"muted\">errors as seed Eqs. 8.8–8.14: relative to the mean "
         "|y| (normalizer); – where not measured</p>\n";
}

std::string Sensitivity(const app::StudyReport& r) {
  if (r.sensitivity.empty()) return Missing("no sensitivity run recorded (rotorstudy gsa NAME …)");
  std::string h;
  for (const auto& run : r.sensitivity) h += Plot(RenderSobolSvg(run));
  return h;
}

bool IsNoisePlot(const std::string& name) {
  return name.rfind("carpet_", 0) == 0 || name.rfind("microphone_", 0) == 0;
}
bool IsHhcPlot(const std::string& name) {
  return name.rfind("hhc_", 0) == 0 || name == "flap_deflection.svg";
}

std::string Rotor(const app::StudyReport& r) {
  if (r.status.study.kind != "rotor") return Missing("not a rotor study");
  if (!r.rotor) return Missing("no feasible rotor design yet");
  const app::RotorReport& rotor = *r.rotor;
  std::string h = fmt::format("<p>best feasible design: evaluation {}</p>\n", rotor.evaluation_id);
  h += "<h3>Fan plot</h3>\n";
  if (rotor.fan.rpm.empty()) {
    h += Missing("no fan plot: " + rotor.fan.message);
  } else {
    LinePlot fan = FanPlot(rotor.fan.rpm, rotor.fan.hz, rotor.fan.modes, rotor.fan.nominal_rpm,
                           fmt::format("Fan plot of evaluation {}", rotor.evaluation_id));
    fan.clip_id = "report-fan";
    h += Plot(RenderSvg(fan));
  }
  h += "<h3>Hub loads and disk</h3>\n";
  std::vector<std::pair<std::string, std::string>> plots;
  if (rotor.detail_json) {
    try {
      plots = RenderEvaluationPlots(*rotor.detail_json,
                                    fmt::format("evaluation {}", rotor.evaluation_id));
    } catch (const Error& e) {
      h += Missing(e.what());
    }
  }
  if (plots.empty())
    h += Missing(
        "no forward-flight histories for this design (fidelity or skipped by a cheap constraint)");
  for (const auto& [name, svg] : plots) {
    if (!IsNoisePlot(name) && !IsHhcPlot(name)) h += Plot(svg);  // their sections show those
  }
  return h;
}

// The best feasible rotor design's detail JSON; nullopt with *missing the paragraph that says why
// there is none.
std::optional<nlohmann::json> RotorDetail(const app::StudyReport& r, std::string* missing) {
  if (r.status.study.kind != "rotor") {
    *missing = Missing("not a rotor study");
  } else if (!r.rotor || !r.rotor->detail_json) {
    *missing = Missing("no feasible rotor design yet");
  } else {
    try {
      return nlohmann::json::parse(*r.rotor->detail_json);
    } catch (const nlohmann::json::exception& e) {
      *missing = Missing(std::string("the design's detail is not JSON: ") + e.what());
    }
  }
  return std::nullopt;
}

std::string CarpetNoise(const app::StudyReport& r) {
  std::string missing;
  const std::optional<nlohmann::json> found = RotorDetail(r, &missing);
  if (!found) return missing;
  const nlohmann::json& detail = *found;
  if (!detail.contains("noise")) {
    return Missing(
        "no acoustics for this design (its condition is not in the [noise] section's conditions)");
  }
  std::string h;
  try {
    for (const auto& [name, svg] :
         RenderNoisePlots(detail["noise"], fmt::format("evaluation {}", r.rotor->evaluation_id))) {
      h += Plot(svg);
    }
  } catch (const Error& e) {
    return Missing(e.what());
  }
  return h;
}
// The best design's HHC run (a study with [active]): the controller's updates and its plots.
std::string HhcHistory(const app::StudyReport& r) {
  std::string missing;
  const std::optional<nlohmann::json> found = RotorDetail(r, &missing);
  if (!found) return missing;
  const nlohmann::json& detail = *found;
  if (!detail.contains("hhc")) {
    return Missing(
        "no HHC run for this design (the study has no [active] section, or not at its "
        "condition)");
  }
  std::string h;
  try {
    const nlohmann::json& hhc = detail.at("hhc");
    h += fmt::format("<p>{} control of evaluation {}: {} periodic re-solves</p>\n",
                     Escape(hhc.at("control").get<std::string>()), r.rotor->evaluation_id,
                     hhc.at("plant_solves").get<int>());
    h += "<table class=\"hhc\">\n" + Row({"update", "J [-]", "c_wu [-]", "peak [deg]", "j_v [-]",
                                          "j_p [W]", "wake residual [-]"},
                                         true);
    for (const auto& u : hhc.at("updates")) {
      h += Row({fmt::format("{}", u.at("update").get<int>()),
                fmt::format("{:.4g}", u.at("cost").get<double>()),
                fmt::format("{:.3g}", u.at("c_wu").get<double>()),
                fmt::format("{:.3f}", u.at("peak_deg").get<double>()),
                fmt::format("{:.4g}", u.at("j_v").get<double>()),
                fmt::format("{:.1f}", u.at("j_p").get<double>()),
                fmt::format("{:.2e}", u.at("wake_residual").get<double>())},
               false);
    }
    h += "</table>\n";
    for (const auto& [name, svg] :
         RenderHhcPlots(detail, fmt::format("evaluation {}", r.rotor->evaluation_id))) {
      h += Plot(svg);
    }
  } catch (const nlohmann::json::exception& e) {
    return Missing(std::string("the design's HHC detail is malformed: ") + e.what());
  } catch (const Error& e) {
    return Missing(e.what());
  }
  return h;
}

const std::vector<Section>& Sections() {
  static const std::vector<Section> sections = {
      {"summary", "Summary", Summary},
      {"progress", "Progress and failures", Progress},
      {"best", "Best feasible designs", Best},
      {"ego", "EGO convergence", Ego},
      {"designs", "All designs (parallel coordinates)", Parallel},
      {"pareto", "Pareto front", Pareto},
      {"fits", "Surrogate fits", Fits},
      {"sensitivity", "Sobol' indices", Sensitivity},
      {"rotor", "Rotor: best design", Rotor},
      {"noise", "Rotor: carpet-plane noise", CarpetNoise},
      {"hhc", "Rotor: HHC history", HhcHistory},
  };
  return sections;
}

}  // namespace

std::string RenderReportHtml(const app::StudyReport& report, const std::string& generated_at) {
  const store::StudyRecord& s = report.status.study;
  std::string h = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src "
      "'unsafe-inline'; script-src 'unsafe-inline'; img-src data:\">\n"
      "<title>rotorstudy report: {0}</title>\n<style>{1}</style>\n</head>\n<body>\n"
      "<h1>Study {0}</h1>\n<p class=\"muted\">rotorstudy report generated {2}{3}</p>\n<nav>",
      Escape(s.name), kStyle, Escape(generated_at),
      report.open ? " (evaluations still queued or running)" : "");
  for (const Section& section : Sections()) {
    h += fmt::format("<a href=\"#{}\">{}</a>", section.id, Escape(section.title));
  }
  h += "</nav>\n";
  for (const Section& section : Sections()) {
    h += fmt::format("<section id=\"{}\">\n<h2>{}</h2>\n{}</section>\n", section.id,
                     Escape(section.title), section.body(report));
  }
  h += "<script>" + std::string(kParallelCoordinatesScript) + "</script>\n</body>\n</html>\n";
  return h;
}

}  // namespace rotorstudy::cli
