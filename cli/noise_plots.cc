// Carpet map and microphone plots; see noise_plots.h.
#include "cli/noise_plots.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "cli/svg_plot.h"
#include "engine/core/errors.h"

namespace rotorstudy::cli {

namespace {

std::vector<double> Numbers(const nlohmann::json& j, const char* what) {
  if (!j.is_array())
    throw InputError(fmt::format("evaluation detail: noise {} is not a list", what));
  std::vector<double> out;
  for (const auto& v : j) out.push_back(v.is_number() ? v.get<double>() : NAN);
  return out;
}

}  // namespace

std::string RenderCarpetSvg(const std::vector<double>& x, const std::vector<double>& y,
                            const std::vector<double>& level_db, double threshold_db,
                            const std::string& title) {
  const std::size_t n = x.size();
  if (n < 2 || y.size() != n || level_db.size() != n * n) {
    throw InputError(
        fmt::format("carpet map: {} x, {} y and {} levels", n, y.size(), level_db.size()));
  }
  const int width = 700, height = 600;
  const double left = 70, top = 50, side = 480;  // square plot area [px]
  const double x0 = x.front(), x1 = x.back(), y0 = y.front(), y1 = y.back();
  auto px = [&](double v) { return left + side * (v - x0) / (x1 - x0); };
  auto py = [&](double v) { return top + side * (1.0 - (v - y0) / (y1 - y0)); };
  double lo = INFINITY, hi = -INFINITY;
  for (double l : level_db) {
    if (!std::isfinite(l)) continue;
    lo = std::min(lo, l);
    hi = std::max(hi, l);
  }
  if (!(hi > lo)) hi = lo + 1.0;
  lo = std::floor(lo);
  hi = std::ceil(hi);
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
      "font-family=\"sans-serif\" font-size=\"13\">\n<rect width=\"100%\" height=\"100%\" "
      "fill=\"white\"/>\n<text x=\"{}\" y=\"28\" font-size=\"15\">{}</text>\n",
      width, height, width, height, left, Escape(title));
  // Cells: each point fills the rectangle halfway to its neighbours.
  auto edge = [](const std::vector<double>& v, std::size_t i, bool upper) {
    if (upper) return i + 1 < v.size() ? 0.5 * (v[i] + v[i + 1]) : v[i];
    return i > 0 ? 0.5 * (v[i - 1] + v[i]) : v[i];
  };
  s += "<g class=\"cells\">\n";
  for (std::size_t iy = 0; iy < n; ++iy) {
    for (std::size_t ix = 0; ix < n; ++ix) {
      const double l = level_db[iy * n + ix];
      const double xa = px(edge(x, ix, false)), xb = px(edge(x, ix, true));
      const double ya = py(edge(y, iy, true)), yb = py(edge(y, iy, false));
      s += fmt::format(
          "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" "
          "fill=\"{}\"><title>x/R "
          "{:.2f}, y/R {:.2f}: {:.1f} dB</title></rect>\n",
          xa, ya, xb - xa, yb - ya, std::isfinite(l) ? Viridis((l - lo) / (hi - lo)) : "#ccc",
          x[ix], y[iy], l);
    }
  }
  s += "</g>\n";
  // Threshold contour by marching squares over the points (linear interpolation on the edges).
  s += fmt::format("<g class=\"threshold\" stroke=\"white\" stroke-width=\"2.2\" fill=\"none\">\n");
  for (std::size_t iy = 0; iy + 1 < n; ++iy) {
    for (std::size_t ix = 0; ix + 1 < n; ++ix) {
      const double v[4] = {level_db[iy * n + ix], level_db[iy * n + ix + 1],
                           level_db[(iy + 1) * n + ix + 1], level_db[(iy + 1) * n + ix]};
      const double cx[4] = {x[ix], x[ix + 1], x[ix + 1], x[ix]};
      const double cy[4] = {y[iy], y[iy], y[iy + 1], y[iy + 1]};
      std::vector<std::pair<double, double>> cut;
      for (int e = 0; e < 4; ++e) {
        const double a = v[e] - threshold_db, b = v[(e + 1) % 4] - threshold_db;
        if ((a < 0.0) == (b < 0.0) || !std::isfinite(a) || !std::isfinite(b)) continue;
        const double u = a / (a - b);
        cut.emplace_back(cx[e] + u * (cx[(e + 1) % 4] - cx[e]),
                         cy[e] + u * (cy[(e + 1) % 4] - cy[e]));
      }
      for (std::size_t k = 0; k + 1 < cut.size(); k += 2) {
        s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\"/>\n",
                         px(cut[k].first), py(cut[k].second), px(cut[k + 1].first),
                         py(cut[k + 1].second));
      }
    }
  }
  s += "</g>\n";
  // Disk outline, hub, flight direction, side labels, frame and axes.
  const double r_px = side / (x1 - x0);
  s += fmt::format(
      "<circle class=\"disk\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" fill=\"none\" "
      "stroke=\"black\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>\n"
      "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3\" fill=\"black\"/>\n",
      px(0.0), py(0.0), r_px, px(0.0), py(0.0));
  s += fmt::format(
      "<g class=\"flight\"><line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" "
      "stroke=\"black\" stroke-width=\"2\"/><polygon points=\"{2:.1f},{1:.1f} {3:.1f},{4:.1f} "
      "{3:.1f},{5:.1f}\" fill=\"black\"/><text x=\"{2:.1f}\" y=\"{6:.1f}\">flight</text></g>\n",
      left + 80, top + side + 48, left + 20, left + 32, top + side + 43, top + side + 53,
      top + side + 66);
  s += fmt::format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" fill=\"white\">advancing "
      "side</text>\n"
      "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" fill=\"white\">retreating "
      "side</text>\n",
      left + side / 2, top + 18, left + side / 2, top + side - 8);
  s += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n", left,
      top, side, side);
  for (double t = std::ceil(x0); t <= x1 + 1e-9; t += 1.0) {
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{:g}</text>\n", px(t),
                     top + side + 18, t);
  }
  for (double t = std::ceil(y0); t <= y1 + 1e-9; t += 1.0) {
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{:g}</text>\n", left - 6,
                     py(t) + 4, t);
  }
  s += fmt::format(
      "<text class=\"x-label\" x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">x/R [-] "
      "(aft)</text>\n"
      "<text class=\"y-label\" transform=\"translate({:.1f},{:.1f}) rotate(-90)\" "
      "text-anchor=\"middle\">y/R [-] (starboard)</text>\n",
      left + side / 2 + 60, top + side + 36, left - 40, top + side / 2);
  // Colour bar with the threshold marked.
  const double bx = left + side + 40, bw = 22;
  s += "<g class=\"colorbar\">\n";
  for (int k = 0; k < 64; ++k) {
    const double t0 = k / 64.0;
    s += fmt::format(
        "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{}\" height=\"{:.2f}\" fill=\"{}\"/>\n", bx,
        top + side * (1.0 - (k + 1) / 64.0), bw, side / 64.0 + 0.5, Viridis(t0 + 0.5 / 64.0));
  }
  const double step = hi - lo > 20 ? 5.0 : 2.0;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9; t += step) {
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\">{:g}</text>\n", bx + bw + 6,
                     top + side * (1.0 - (t - lo) / (hi - lo)) + 4, t);
  }
  if (threshold_db > lo && threshold_db < hi) {
    const double ty = top + side * (1.0 - (threshold_db - lo) / (hi - lo));
    s += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"white\" "
        "stroke-width=\"2.2\"/>\n",
        bx, ty, bx + bw, ty);
  }
  s += fmt::format(
      "<text class=\"bar-label\" transform=\"translate({:.1f},{:.1f}) rotate(-90)\" "
      "text-anchor=\"middle\">BVISPL "
      "[dB re 20 uPa], white: {:g} dB</text>\n</g>\n</svg>\n",
      bx + bw + 50, top + side / 2, threshold_db);
  return s;
}

std::vector<std::pair<std::string, std::string>> RenderNoisePlots(const nlohmann::json& noise,
                                                                  const std::string& title) {
  std::vector<std::pair<std::string, std::string>> plots;
  try {
    const nlohmann::json& carpet = noise.at("carpet");
    plots.emplace_back(
        "carpet_bvispl.svg",
        RenderCarpetSvg(
            Numbers(carpet.at("x_over_radius"), "x"), Numbers(carpet.at("y_over_radius"), "y"),
            Numbers(carpet.at("bvispl_db"), "levels"), noise.at("threshold_db").get<double>(),
            fmt::format("{}: BVI level on the carpet ({:.2f}R below the hub)", title,
                        carpet.at("depth_over_radius").get<double>())));
    const nlohmann::json& mic = noise.at("microphone");
    LinePlot plot;
    plot.title = fmt::format("{}: pressure at the skid microphone, one revolution", title);
    plot.x_label = "observer time [ms]";
    plot.y_label = "acoustic pressure [Pa]";
    const std::vector<double> thickness = Numbers(mic.at("thickness_pa"), "thickness");
    const std::vector<double> loading = Numbers(mic.at("loading_pa"), "loading");
    const double period_ms = 1e3 * mic.at("period_s").get<double>();
    std::vector<double> t;
    for (std::size_t j = 0; j < loading.size(); ++j) t.push_back(period_ms * j / loading.size());
    std::vector<double> total(loading.size());
    for (std::size_t i = 0; i < total.size() && i < thickness.size(); ++i) {
      total[i] = thickness[i] + loading[i];
    }
    auto add = [&](const char* name, const std::vector<double>& y, const char* color, bool dashed) {
      PlotSeries series;
      series.name = name;
      series.x = t;
      series.y = y;
      series.color = color;
      series.dashed = dashed;
      plot.series.push_back(std::move(series));
    };
    add("total", total, "#222222", false);
    add("loading", loading, "#d1495b", true);
    add("thickness", thickness, "#2e86ab", true);
    plots.emplace_back("microphone_pressure.svg", RenderSvg(plot));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("evaluation detail: malformed noise object: {}", e.what()));
  }
  return plots;
}

}  // namespace rotorstudy::cli
