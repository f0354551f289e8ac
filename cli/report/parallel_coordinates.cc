// The parallel-coordinates plot; see parallel_coordinates.h.
#include "cli/report/parallel_coordinates.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "cli/report/report_format.h"

namespace rotorstudy::cli {
namespace {

// Failed evaluations: red, short dashes; infeasible ones: grey, longer dashes.
constexpr const char* kFailedColour = "#d62728";
constexpr const char* kFailedDash = "2 2";
constexpr const char* kInfeasibleDash = "4 3";

struct Axis {
  std::string label;  // name [units]
  bool variable = false;
  std::size_t index = 0;  // into x or values
  double lo = INFINITY, hi = -INFINITY;
};

}  // namespace

std::string RenderParallelCoordinatesSvg(const app::StudyReport& report) {
  const store::StudyRecord& study = report.status.study;
  std::vector<Axis> axes;
  const auto& variables = study.space.variables();
  for (std::size_t j = 0; j < variables.size(); ++j) {
    axes.push_back({WithUnits(variables[j].name, variables[j].units), true, j});
  }
  int colour_output = -1;
  for (const char* role : {"objective", "constraint"}) {
    for (std::size_t k = 0; k < study.outputs.size(); ++k) {
      const store::OutputRecord& o = study.outputs[k];
      if (o.role != role) continue;
      if (colour_output < 0 && std::string(role) == "objective")
        colour_output = static_cast<int>(k);
      axes.push_back({WithUnits(o.spec.name, o.spec.units), false, k});
    }
  }
  // Done and failed evaluations are drawn (a failed one through the axes it has values on, its
  // variables at least); cancelled, queued and running ones have no outcome and are only counted.
  // Failed lines first, then infeasible, then feasible: the coloured lines stay on top.
  std::vector<const store::ReportEvaluationRow*> rows;
  int failed = 0, infeasible = 0, feasible = 0, cancelled = 0, pending = 0;
  for (const auto& e : report.evaluations) {
    if (e.status == store::EvalStatus::kFailed) ++failed;
    if (e.status == store::EvalStatus::kCancelled) ++cancelled;
    if (e.status == store::EvalStatus::kQueued || e.status == store::EvalStatus::kRunning)
      ++pending;
    if (e.status == store::EvalStatus::kDone)
      ++(e.feasible.value_or(false) ? feasible : infeasible);
  }
  for (int pass = 0; pass < 3; ++pass) {
    for (const auto& e : report.evaluations) {
      const bool is_failed = e.status == store::EvalStatus::kFailed;
      const bool is_done = e.status == store::EvalStatus::kDone;
      const bool ok = is_done && e.feasible.value_or(false);
      if ((pass == 0 && is_failed) || (pass == 1 && is_done && !ok) || (pass == 2 && ok))
        rows.push_back(&e);
    }
  }
  if (rows.empty()) {
    return fmt::format(
        "<p>No evaluation is done or failed yet ({} cancelled, {} queued or running).</p>\n",
        cancelled, pending);
  }
  auto value = [](const store::ReportEvaluationRow& e, const Axis& a) {
    return a.variable ? e.x[a.index] : e.values[a.index];
  };
  for (Axis& a : axes) {
    if (a.variable) {
      a.lo = variables[a.index].lower;
      a.hi = variables[a.index].upper;
      continue;
    }
    for (const auto* e : rows) {
      const double v = a.index < e->values.size() ? value(*e, a) : NAN;
      if (std::isfinite(v)) a.lo = std::min(a.lo, v), a.hi = std::max(a.hi, v);
    }
    if (!std::isfinite(a.lo)) a.lo = 0.0, a.hi = 1.0;
    if (a.hi <= a.lo) a.hi = a.lo + std::max(1.0, std::abs(a.lo)) * 1e-6, a.lo -= 0.0;
  }
  double c_lo = INFINITY, c_hi = -INFINITY;
  if (colour_output >= 0) {
    for (const auto* e : rows) {
      const double v = e->values[static_cast<std::size_t>(colour_output)];
      if (e->feasible.value_or(false) && std::isfinite(v)) {
        c_lo = std::min(c_lo, v), c_hi = std::max(c_hi, v);
      }
    }
  }
  const double spacing = 84.0, left = 70.0, top = 130.0, plot_h = 300.0;
  // At least as wide as the two lines of counts and hints under the plot.
  const double width =
      std::max(left + spacing * static_cast<double>(axes.size() - 1) + 190.0, 660.0);
  const double height = top + plot_h + 74.0;
  const double bottom = top + plot_h;
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"pc\" class=\"parallel-coordinates\" "
      "width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} {1:.0f}\" data-top=\"{2}\" "
      "data-bottom=\"{3}\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"11\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      width, height, top, bottom);
  svg += "<g class=\"pc-lines\">\n";
  for (const auto* e : rows) {
    std::string points, t;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const double v =
          axes[a].variable || axes[a].index < e->values.size() ? value(*e, axes[a]) : NAN;
      const double u = std::isfinite(v) ? (v - axes[a].lo) / (axes[a].hi - axes[a].lo) : NAN;
      t += (a ? "," : "") + (std::isfinite(u) ? fmt::format("{:.4f}", u) : std::string("NaN"));
      if (!std::isfinite(u)) continue;
      points += fmt::format("{:.1f},{:.1f} ", left + spacing * static_cast<double>(a),
                            bottom - std::clamp(u, 0.0, 1.0) * plot_h);
    }
    const bool is_failed = e->status == store::EvalStatus::kFailed;
    const bool ok = !is_failed && e->feasible.value_or(false);
    std::string colour = is_failed ? kFailedColour : "#9a9a9a";
    if (ok && colour_output >= 0) {
      const double v = e->values[static_cast<std::size_t>(colour_output)];
      colour =
          std::isfinite(v) ? Viridis(c_hi > c_lo ? (v - c_lo) / (c_hi - c_lo) : 0.5) : "#9a9a9a";
    }
    std::string style, what;
    if (is_failed) {
      style = fmt::format(" stroke-dasharray=\"{}\"", kFailedDash);
      what = " (failed" + (e->error.empty() ? std::string() : ": " + Escape(e->error)) + ")";
    } else if (!ok) {
      style = fmt::format(" stroke-dasharray=\"{}\" stroke-opacity=\"0.7\"", kInfeasibleDash);
      what = " (infeasible)";
    }
    svg += fmt::format(
        "<polyline class=\"pc-line {}\" data-id=\"{}\" data-t=\"{}\" fill=\"none\" "
        "stroke=\"{}\" stroke-width=\"{}\"{} points=\"{}\"><title>evaluation {}{}</title>"
        "</polyline>\n",
        is_failed ? "failed"
        : ok      ? "feasible"
                  : "infeasible",
        e->evaluation_id, t, colour,
        ok          ? 1.4
        : is_failed ? 1.2
                    : 1.0,
        style, points, e->evaluation_id, what);
  }
  svg += "</g>\n<g class=\"pc-axes\">\n";
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const double x = left + spacing * static_cast<double>(a);
    svg += fmt::format(
        "<line class=\"pc-axis\" x1=\"{0:.1f}\" y1=\"{1}\" x2=\"{0:.1f}\" y2=\"{2}\" "
        "stroke=\"black\"/>\n"
        "<text class=\"pc-label\" x=\"{0:.1f}\" y=\"{3}\" transform=\"rotate(-35 {0:.1f} {3})\" "
        "text-anchor=\"start\" font-size=\"12\">{4}</text>\n"
        "<text class=\"pc-tick\" x=\"{5:.1f}\" y=\"{6}\" text-anchor=\"end\">{7}</text>\n"
        "<text class=\"pc-tick\" x=\"{5:.1f}\" y=\"{8}\" text-anchor=\"end\">{9}</text>\n"
        "<rect class=\"pc-hit\" data-axis=\"{10}\" x=\"{11:.1f}\" y=\"{1}\" width=\"20\" "
        "height=\"{12}\" fill=\"transparent\" cursor=\"ns-resize\"/>\n",
        x, top, bottom, top - 14, Escape(axes[a].label), x - 4, top + 4, ShortNumber(axes[a].hi),
        bottom + 4, ShortNumber(axes[a].lo), a, x - 10, plot_h);
  }
  svg += "</g>\n<g class=\"pc-brushes\"></g>\n";
  // Legend: the colour scale of the objective and the infeasible style.
  const double lx = left + spacing * static_cast<double>(axes.size() - 1) + 50.0;
  if (colour_output >= 0 && c_hi >= c_lo) {
    const std::string name =
        WithUnits(study.outputs[static_cast<std::size_t>(colour_output)].spec.name,
                  study.outputs[static_cast<std::size_t>(colour_output)].spec.units);
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{}\" font-size=\"12\">colour: {}</text>\n", lx,
                       top - 4, Escape(name));
    for (int k = 0; k < 50; ++k) {
      svg += fmt::format(
          "<rect class=\"pc-colour-bar\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"14\" height=\"4.5\" "
          "fill=\"{}\"/>\n",
          lx, top + 6 + 4 * k, Viridis(1.0 - (k + 0.5) / 50.0));
    }
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{}\">{}</text>\n", lx + 18, top + 14,
                       ShortNumber(c_hi));
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{}\">{}</text>\n", lx + 18, top + 206,
                       ShortNumber(c_lo));
  }
  // The two styles of lines that are not coloured: a sample line, its name to the right.
  auto legend_entry = [&](const char* name, double y, const std::string& stroke) {
    return fmt::format(
        "<line class=\"legend-{0}\" x1=\"{1:.1f}\" y1=\"{2}\" x2=\"{3:.1f}\" y2=\"{2}\" {4}/>\n"
        "<text x=\"{5:.1f}\" y=\"{6}\">{0}</text>\n",
        name, lx, y, lx + 30, stroke, lx + 36, y + 4);
  };
  svg += "<g class=\"pc-legend\">\n" +
         legend_entry("infeasible", top + 236,
                      fmt::format("stroke=\"#9a9a9a\" stroke-dasharray=\"{}\"", kInfeasibleDash)) +
         legend_entry("failed", top + 256,
                      fmt::format("stroke=\"{}\" stroke-width=\"1.2\" stroke-dasharray=\"{}\"",
                                  kFailedColour, kFailedDash)) +
         "</g>\n";
  const std::string not_drawn =
      cancelled + pending == 0
          ? std::string()
          : fmt::format("; not drawn: {} cancelled, {} queued or running", cancelled, pending);
  svg += fmt::format(
      "<text class=\"pc-counts\" x=\"{}\" y=\"{:.0f}\" font-size=\"11\">{} designs: {} feasible, "
      "{} infeasible, {} failed{}</text>\n",
      12, height - 30, rows.size(), feasible, infeasible, failed, not_drawn);
  svg += fmt::format(
      "<text class=\"pc-hint\" x=\"{}\" y=\"{:.0f}\" font-size=\"11\">Failed lines stop where "
      "outputs are missing. Drag along an axis to filter, double-click to clear.</text>\n",
      12, height - 12);
  svg += "</svg>\n";
  return svg;
}

const char* const kParallelCoordinatesScript = R"JS(
(function () {
  var svg = document.getElementById('pc');
  if (!svg) return;
  var top = +svg.dataset.top, bottom = +svg.dataset.bottom;
  var lines = Array.prototype.slice.call(svg.querySelectorAll('.pc-line'));
  var t = lines.map(function (l) { return l.dataset.t.split(',').map(Number); });
  var layer = svg.querySelector('.pc-brushes');
  var count = document.getElementById('pc-count');
  var brushes = {};
  function update() {
    var n = 0;
    lines.forEach(function (l, i) {
      var keep = true;
      for (var k in brushes) {
        var v = t[i][k], b = brushes[k];
        if (!(v >= b[0] && v <= b[1])) { keep = false; break; }
      }
      l.classList.toggle('filtered', !keep);
      if (keep) n++;
    });
    if (count) count.textContent = n + ' of ' + lines.length + ' designs selected';
    var rows = document.querySelectorAll('tr[data-evaluation]');
    var kept = {};
    lines.forEach(function (l) { if (!l.classList.contains('filtered')) kept[l.dataset.id] = 1; });
    rows.forEach(function (r) { r.classList.toggle('filtered', !kept[r.dataset.evaluation]); });
  }
  function svgY(event) {
    var p = svg.createSVGPoint();
    p.x = event.clientX; p.y = event.clientY;
    return p.matrixTransform(svg.getScreenCTM().inverse()).y;
  }
  function toT(y) { return Math.min(1, Math.max(0, (bottom - y) / (bottom - top))); }
  var drag = null;
  svg.querySelectorAll('.pc-hit').forEach(function (hit) {
    var axis = hit.dataset.axis;
    hit.addEventListener('mousedown', function (event) {
      event.preventDefault();
      var rect = layer.querySelector('[data-axis="' + axis + '"]');
      if (!rect) {
        rect = document.createElementNS('http://www.w3.org/2000/svg', 'rect');
        rect.setAttribute('class', 'pc-brush');
        rect.setAttribute('data-axis', axis);
        rect.setAttribute('x', +hit.getAttribute('x') + 3);
        rect.setAttribute('width', 14);
        layer.appendChild(rect);
      }
      drag = { axis: axis, y0: svgY(event), rect: rect };
    });
    hit.addEventListener('dblclick', function () {
      delete brushes[axis];
      var rect = layer.querySelector('[data-axis="' + axis + '"]');
      if (rect) rect.remove();
      update();
    });
  });
  window.addEventListener('mousemove', function (event) {
    if (!drag) return;
    var y1 = svgY(event), a = Math.max(top, Math.min(drag.y0, y1)),
        b = Math.min(bottom, Math.max(drag.y0, y1));
    drag.rect.setAttribute('y', a);
    drag.rect.setAttribute('height', Math.max(1, b - a));
    brushes[drag.axis] = [toT(b), toT(a)];
    update();
  });
  window.addEventListener('mouseup', function () { drag = null; });
  update();
})();
)JS";

}  // namespace rotorstudy::cli
