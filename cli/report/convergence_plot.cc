// The EGO convergence plot; see convergence_plot.h.
#include "cli/report/convergence_plot.h"

#include <fmt/format.h>

#include <cmath>

#include "cli/svg_plot.h"

namespace rotorstudy::cli {
namespace {

// Drops the outer <svg …> line and the closing tag so a panel nests in another document.
std::string Inner(const std::string& svg) {
  const std::size_t open = svg.find('>');
  const std::size_t close = svg.rfind("</svg>");
  return svg.substr(open + 1, close - open - 1);
}

}  // namespace

std::string RenderConvergenceSvg(const app::EgoConvergence& c, const std::string& id) {
  const int width = 760, panel = 280;
  LinePlot best, weight, criterion;
  best.title = fmt::format("EGO convergence of study {}", c.study.name);
  best.x_label = "designs evaluated [count]";
  weight.x_label = best.x_label;
  criterion.x_label = best.x_label;
  bool positive = true, any_criterion = false;
  std::string value_label;
  for (const app::EgoRunConvergence& run : c.runs) {
    if (value_label.empty()) value_label = run.value_label;
    if (value_label != run.value_label) value_label = "best value";
    PlotSeries b;
    b.name = fmt::format("run {} best{}", run.ordinal, run.multi_objective ? " (hypervolume)" : "");
    b.staircase = true;
    b.markers = true;
    b.css_class = "best";
    PlotSeries w;
    w.name = fmt::format("run {} w", run.ordinal);
    w.markers = true;
    w.line_width = 1.0;
    w.css_class = "weight";
    PlotSeries m;
    m.name = fmt::format("run {} largest {}", run.ordinal, run.criterion);
    m.markers = true;
    m.line_width = 1.0;
    m.css_class = "criterion";
    for (const app::EgoConvergencePoint& p : run.points) {
      b.x.push_back(p.designs);
      b.y.push_back(p.best);
      if (p.iteration < 0) continue;
      w.x.push_back(p.designs);
      w.y.push_back(p.w);
      m.x.push_back(p.designs);
      m.y.push_back(p.max_criterion);
      if (std::isfinite(p.max_criterion)) {
        any_criterion = true;
        positive = positive && p.max_criterion > 0.0;
      }
    }
    const std::string color[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
    b.color = w.color = m.color = color[run.ordinal % 5];
    best.series.push_back(std::move(b));
    weight.series.push_back(std::move(w));
    criterion.series.push_back(std::move(m));
  }
  best.y_label = value_label.empty() ? "best feasible value" : "best feasible " + value_label;
  if (c.runs.empty()) best.note = "no EGO run";
  weight.title = "WEIF weight w per iteration";
  weight.y_label = "w [-]";
  weight.y_min = 0.0;
  weight.y_max = 1.0;
  criterion.title = "largest criterion of each iteration's proposal";
  criterion.y_label = "largest criterion [objective units]";
  criterion.log_y = any_criterion && positive;
  if (criterion.log_y) criterion.y_label += ", log scale";
  best.clip_id = id + "-best";
  weight.clip_id = id + "-weight";
  criterion.clip_id = id + "-criterion";
  best.width_px = weight.width_px = criterion.width_px = width;
  best.right_margin_px = weight.right_margin_px = criterion.right_margin_px = 230.0;  // aligned x
  best.height_px = weight.height_px = criterion.height_px = panel;
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"convergence\" width=\"{0}\" "
      "height=\"{1}\" viewBox=\"0 0 {0} {1}\" font-family=\"Helvetica, Arial, sans-serif\" "
      "font-size=\"12\">\n",
      width, 3 * panel);
  int k = 0;
  for (const LinePlot* p : {&best, &weight, &criterion}) {
    svg += fmt::format("<svg class=\"panel\" x=\"0\" y=\"{}\" width=\"{}\" height=\"{}\">",
                       k * panel, width, panel);
    svg += Inner(RenderSvg(*p));
    svg += "</svg>\n";
    ++k;
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace rotorstudy::cli
