// The Sobol' index bar chart; see sobol_chart.h.
#include "cli/report/sobol_chart.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "cli/report/report_format.h"

namespace rotorstudy::cli {

std::string RenderSobolSvg(const store::SensitivityRunRecord& run) {
  const double left = 90, right = 30, top = 56, row = 34, width = 680;
  const double n = static_cast<double>(run.indices.size());
  const double height = top + row * std::max(1.0, n) + 50;
  double hi = 1.0, lo = 0.0;
  for (const auto& i : run.indices) {
    hi = std::max({hi, i.first_high, i.total_high});
    lo = std::min({lo, i.first_low, i.total_low});
  }
  const double pw = width - left - right;
  auto px = [&](double v) { return left + (v - lo) / (hi - lo) * pw; };
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"sobol\" width=\"{0}\" height=\"{1:.0f}\" "
      "viewBox=\"0 0 {0} {1:.0f}\" font-family=\"Helvetica, Arial, sans-serif\" "
      "font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text class=\"title\" x=\"{2}\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">Sobol' "
      "indices of fit {3} ({4} of {5}), {6:.0f} % intervals</text>\n",
      width, height, width / 2, run.fit_id, Escape(run.surrogate), Escape(run.response),
      100.0 * run.confidence_level);
  // Legend.
  svg += fmt::format(
      "<rect x=\"{0}\" y=\"30\" width=\"12\" height=\"10\" fill=\"#1f77b4\"/><text x=\"{1}\" "
      "y=\"39\">first order S_i</text><rect x=\"{2}\" y=\"30\" width=\"12\" height=\"10\" "
      "fill=\"#ff7f0e\"/><text x=\"{3}\" y=\"39\">total T_i</text>\n",
      left, left + 16, left + 130, left + 146);
  const double frame_h = row * std::max(1.0, n);
  for (double t = 0.0; t <= hi + 1e-9; t += 0.2) {
    svg += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1}\" x2=\"{0:.1f}\" y2=\"{2}\" stroke=\"#e5e5e5\"/>"
        "<text class=\"tick\" x=\"{0:.1f}\" y=\"{3}\" text-anchor=\"middle\">{4:g}</text>\n",
        px(t), top, top + frame_h, top + frame_h + 16, t);
  }
  svg += fmt::format(
      "<rect class=\"frame\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" "
      "stroke=\"black\"/>\n<text class=\"x-label\" x=\"{}\" y=\"{:.0f}\" "
      "text-anchor=\"middle\">index [-] (share of the output's variance)</text>\n",
      left, top, pw, frame_h, left + pw / 2, top + frame_h + 36);
  for (std::size_t k = 0; k < run.indices.size(); ++k) {
    const store::SensitivityIndexRow& i = run.indices[k];
    const double y = top + row * static_cast<double>(k);
    svg += fmt::format(
        "<text class=\"variable\" x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{}{}</text>\n",
        left - 6, y + row / 2 + 4, Escape(i.variable),
        i.kept.has_value() && !*i.kept ? " (fixed)" : "");
    const double values[2][3] = {{i.first, i.first_low, i.first_high},
                                 {i.total, i.total_low, i.total_high}};
    const char* colours[2] = {"#1f77b4", "#ff7f0e"};
    const char* classes[2] = {"bar first", "bar total"};
    for (int b = 0; b < 2; ++b) {
      const double by = y + 5 + b * 12, v = values[b][0];
      const double x0 = px(std::min(0.0, v)), x1 = px(std::max(0.0, v));
      svg += fmt::format(
          "<rect class=\"{}\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"10\" "
          "fill=\"{}\"><title>{} = {:.4g} [{:.4g}, {:.4g}]</title></rect>\n",
          classes[b], x0, by, std::max(0.5, x1 - x0), colours[b], b == 0 ? "S" : "T", v,
          values[b][1], values[b][2]);
      svg += fmt::format(
          "<line class=\"interval\" x1=\"{0:.1f}\" y1=\"{2:.1f}\" x2=\"{1:.1f}\" y2=\"{2:.1f}\" "
          "stroke=\"black\"/><line x1=\"{0:.1f}\" y1=\"{3:.1f}\" x2=\"{0:.1f}\" y2=\"{4:.1f}\" "
          "stroke=\"black\"/><line x1=\"{1:.1f}\" y1=\"{3:.1f}\" x2=\"{1:.1f}\" y2=\"{4:.1f}\" "
          "stroke=\"black\"/>\n",
          px(values[b][1]), px(values[b][2]), by + 5, by + 2, by + 8);
    }
  }
  if (run.threshold) {
    svg += fmt::format(
        "<line class=\"threshold\" x1=\"{0:.1f}\" y1=\"{1}\" x2=\"{0:.1f}\" y2=\"{2}\" "
        "stroke=\"#c0392b\" stroke-dasharray=\"5 3\"/><text x=\"{3:.1f}\" y=\"{4}\" "
        "fill=\"#c0392b\">elimination threshold {5:g}</text>\n",
        px(*run.threshold), top, top + frame_h, px(*run.threshold) + 4, top - 4, *run.threshold);
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace rotorstudy::cli
