// The parallel-coordinates plot; see parallel_coordinates.h.
#include "cli/report/parallel_coordinates.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "cli/report/report_format.h"

namespace rotorstudy::cli {
namespace {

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
  for (const std::string& role : {"objective", "constraint"}) {
    for (std::size_t k = 0; k < study.outputs.size(); ++k) {
      const store::OutputRecord& o = study.outputs[k];
      if (o.role != role) continue;
      if (colour_output < 0 && role == std::string("objective"))
        colour_output = static_cast<int>(k);
      axes.push_back({WithUnits(o.spec.name, o.spec.units), false, k});
    }
  }
  std::vector<const store::ReportEvaluationRow*> rows;
  for (const auto& e : report.evaluations) {
    if (e.status == store::EvalStatus::kDone) rows.push_back(&e);
  }
  if (rows.empty()) return "<p>No evaluation is done yet.</p>\n";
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
      const double v = value(*e, a);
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
  const double width = left + spacing * static_cast<double>(axes.size() - 1) + 190.0;
  const double height = top + plot_h + 60.0;
  const double bottom = top + plot_h;
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"pc\" class=\"parallel-coordinates\" "
      "width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} {1:.0f}\" data-top=\"{2}\" "
      "data-bottom=\"{3}\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"11\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      width, height, top, bottom);
  svg += "<g class=\"pc-lines\">\n";
  int feasible = 0;
  for (const auto* e : rows) {
    std::string points, t;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const double v = value(*e, axes[a]);
      const double u = std::isfinite(v) ? (v - axes[a].lo) / (axes[a].hi - axes[a].lo) : NAN;
      t += (a ? "," : "") + (std::isfinite(u) ? fmt::format("{:.4f}", u) : std::string("NaN"));
      if (!std::isfinite(u)) continue;
      points += fmt::format("{:.1f},{:.1f} ", left + spacing * static_cast<double>(a),
                            bottom - std::clamp(u, 0.0, 1.0) * plot_h);
    }
    const bool ok = e->feasible.value_or(false);
    feasible += ok ? 1 : 0;
    std::string colour = "#9a9a9a";
    if (ok && colour_output >= 0) {
      const double v = e->values[static_cast<std::size_t>(colour_output)];
      colour =
          std::isfinite(v) ? Viridis(c_hi > c_lo ? (v - c_lo) / (c_hi - c_lo) : 0.5) : "#9a9a9a";
    }
    svg += fmt::format(
        "<polyline class=\"pc-line {}\" data-id=\"{}\" data-t=\"{}\" fill=\"none\" "
        "stroke=\"{}\" stroke-width=\"{}\"{} points=\"{}\"><title>evaluation {}{}</title>"
        "</polyline>\n",
        ok ? "feasible" : "infeasible", e->evaluation_id, t, colour, ok ? 1.4 : 1.0,
        ok ? "" : " stroke-dasharray=\"4 3\" stroke-opacity=\"0.7\"", points, e->evaluation_id,
        ok ? "" : " (infeasible)");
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
  svg += fmt::format(
      "<line x1=\"{0:.1f}\" y1=\"{1}\" x2=\"{2:.1f}\" y2=\"{1}\" stroke=\"#9a9a9a\" "
      "stroke-dasharray=\"4 3\"/>\n<text x=\"{0:.1f}\" y=\"{3}\">infeasible</text>\n",
      lx, top + 236, lx + 30, top + 252);
  svg += fmt::format(
      "<text x=\"{}\" y=\"{:.0f}\" font-size=\"12\">{} designs ({} feasible); drag along an axis "
      "to filter, double-click it to clear</text>\n",
      left, height - 14, rows.size(), feasible);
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
