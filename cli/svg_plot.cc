// SVG line plots; see svg_plot.h.
#include "cli/svg_plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "engine/core/errors.h"

namespace rotorstudy::cli {

namespace {

constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                    "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};

// A value on the (possibly logarithmic) axis.
double Axis(double v, bool log) { return log ? std::log10(v) : v; }

bool Usable(double v, bool log) { return std::isfinite(v) && (!log || v > 0.0); }

// Tick positions (in axis units) with a "nice" step of 1, 2 or 5 × 10^k.
std::vector<double> LinearTicks(double lo, double hi) {
  const double span = hi - lo;
  const double raw = span / 6.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

std::string TickText(double value, bool log) {
  if (log) {
    const double v = std::pow(10.0, value);
    return fmt::format("{:g}", v);
  }
  return fmt::format("{:g}", value);
}

// Approximate width of `text` at `font_px` in a sans-serif font (for placing labels).
double TextWidth(const std::string& text, double font_px) {
  std::size_t chars = 0;
  for (unsigned char c : text) chars += (c & 0xC0) != 0x80 ? 1 : 0;  // UTF-8 code points
  return 0.58 * font_px * static_cast<double>(chars);
}

// The largest font size up to `size` at which `text` fits in `width` pixels (at least 8).
double FittingFont(const std::string& text, double size, double width) {
  const double w = TextWidth(text, size);
  return w <= width ? size : std::max(8.0, size * width / w);
}

std::string ClassAttribute(const std::string& css_class) {
  return css_class.empty() ? "" : fmt::format(" class=\"{}\"", Escape(css_class));
}

}  // namespace

std::string Viridis(double t) {
  // Five stops of matplotlib's viridis, interpolated linearly.
  static const double stops[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(t));
  const double u = t - i;
  int rgb[3];
  for (int c = 0; c < 3; ++c) {
    rgb[c] = static_cast<int>(std::lround(stops[i][c] + (stops[i + 1][c] - stops[i][c]) * u));
  }
  return fmt::format("#{:02x}{:02x}{:02x}", rgb[0], rgb[1], rgb[2]);
}

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string RenderSvg(const LinePlot& plot) {
  // Data ranges in axis units.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const PlotSeries& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!Usable(s.x[i], plot.log_x) || !Usable(s.y[i], plot.log_y)) continue;
      x0 = std::min(x0, Axis(s.x[i], plot.log_x));
      x1 = std::max(x1, Axis(s.x[i], plot.log_x));
      y0 = std::min(y0, Axis(s.y[i], plot.log_y));
      y1 = std::max(y1, Axis(s.y[i], plot.log_y));
    }
  }
  // A range from the data gets 6 % of its span on each side, so extreme points and their
  // markers stay inside the frame.
  auto pad = [](double& lo, double& hi, bool log) {
    if (!std::isfinite(lo) || !std::isfinite(hi)) return;
    if (log) {
      lo = std::floor(lo - 1e-9), hi = std::ceil(hi + 1e-9);
      return;
    }
    const double span = hi > lo ? hi - lo : std::max(std::abs(lo), 1.0);
    lo -= 0.06 * span, hi += 0.06 * span;
  };
  if (plot.x_min < plot.x_max) {
    x0 = Axis(plot.x_min, plot.log_x);
    x1 = Axis(plot.x_max, plot.log_x);
  } else {
    pad(x0, x1, plot.log_x);
  }
  if (plot.y_min < plot.y_max) {
    y0 = Axis(plot.y_min, plot.log_y);
    y1 = Axis(plot.y_max, plot.log_y);
  } else {
    pad(y0, y1, plot.log_y);
  }
  if (!std::isfinite(x0) || !std::isfinite(x1)) x0 = 0.0, x1 = 1.0;
  if (!std::isfinite(y0) || !std::isfinite(y1)) y0 = 0.0, y1 = 1.0;
  if (x1 <= x0) x1 = x0 + 1.0;
  if (y1 <= y0) y1 = y0 + 1.0;
  if (plot.log_x) x0 = std::floor(x0), x1 = std::ceil(x1);
  if (plot.log_y) y0 = std::floor(y0), y1 = std::ceil(y1);

  double legend_width = 0.0;
  for (const PlotSeries& s : plot.series) {
    if (!s.name.empty()) legend_width = std::max(legend_width, TextWidth(s.name, 12));
  }
  const double w = plot.width_px, h = plot.height_px;
  const double left = 78, bottom = 56;
  const double right = plot.right_margin_px >= 0.0 ? plot.right_margin_px
                       : legend_width > 0.0        ? std::min(300.0, 62.0 + legend_width)
                                                   : 24.0;
  const double top = plot.title.empty() ? 20 : (plot.note.empty() ? 44 : 62);
  const double pw = w - left - right, ph = h - top - bottom;
  auto px = [&](double v) { return left + (Axis(v, plot.log_x) - x0) / (x1 - x0) * pw; };
  auto py = [&](double v) { return top + ph - (Axis(v, plot.log_y) - y0) / (y1 - y0) * ph; };
  auto inside = [&](double x, double y) {
    return x >= left - 0.01 && x <= left + pw + 0.01 && y >= top - 0.01 && y <= top + ph + 0.01;
  };

  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} "
      "{1}\" "
      "font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<defs><clipPath id=\"{6}\"><rect x=\"{2}\" y=\"{3}\" width=\"{4}\" height=\"{5}\"/>"
      "</clipPath></defs>\n",
      plot.width_px, plot.height_px, left, top, pw, ph, Escape(plot.clip_id));
  if (!plot.title.empty()) {
    svg += fmt::format(
        "<text class=\"title\" x=\"{}\" y=\"24\" text-anchor=\"middle\" "
        "font-size=\"{:.1f}\">{}</text>\n",
        w / 2, FittingFont(plot.title, 15.0, w - 16), Escape(plot.title));
  }
  if (!plot.note.empty()) {
    svg += fmt::format(
        "<text class=\"note\" x=\"{}\" y=\"44\" text-anchor=\"middle\" font-size=\"{:.1f}\" "
        "fill=\"#555555\">{}</text>\n",
        w / 2, FittingFont(plot.note, 11.0, w - 16), Escape(plot.note));
  }
  // Grid and ticks.
  const std::vector<double> xt = LinearTicks(x0, x1);
  const std::vector<double> yt = LinearTicks(y0, y1);
  for (double t : xt) {
    if (plot.log_x && std::abs(t - std::round(t)) > 1e-9) continue;
    const double x = left + (t - x0) / (x1 - x0) * pw;
    svg += fmt::format(
        "<line x1=\"{0:.2f}\" y1=\"{1}\" x2=\"{0:.2f}\" y2=\"{2}\" stroke=\"#e5e5e5\"/>\n"
        "<text class=\"tick\" x=\"{0:.2f}\" y=\"{3}\" text-anchor=\"middle\">{4}</text>\n",
        x, top, top + ph, top + ph + 16, TickText(t, plot.log_x));
  }
  for (double t : yt) {
    if (plot.log_y && std::abs(t - std::round(t)) > 1e-9) continue;
    const double y = top + ph - (t - y0) / (y1 - y0) * ph;
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1:.2f}\" x2=\"{2}\" y2=\"{1:.2f}\" stroke=\"#e5e5e5\"/>\n"
        "<text class=\"tick\" x=\"{3}\" y=\"{4:.2f}\" text-anchor=\"end\">{5}</text>\n",
        left, y, left + pw, left - 6, y + 4, TickText(t, plot.log_y));
  }
  svg += fmt::format(
      "<rect class=\"frame\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" "
      "stroke=\"black\"/>\n",
      left, top, pw, ph);
  svg += fmt::format("<text class=\"x-label\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
                     left + pw / 2, h - 14, Escape(plot.x_label));
  svg += fmt::format(
      "<text class=\"y-label\" x=\"18\" y=\"{0}\" text-anchor=\"middle\" transform=\"rotate(-90 "
      "18 {0})\">{1}</text>\n",
      top + ph / 2, Escape(plot.y_label));

  // Series.
  int palette = 0;
  std::vector<std::pair<const PlotSeries*, std::string>> legend;
  for (const PlotSeries& s : plot.series) {
    const std::string color = s.color.empty() ? kPalette[palette++ % std::size(kPalette)] : s.color;
    const std::string dash = s.dashed ? " stroke-dasharray=\"6 4\"" : "";
    const std::string cls = ClassAttribute(s.css_class);
    std::string points;
    auto flush = [&]() {
      if (points.empty()) return;
      if (s.line_width > 0.0) {
        svg += fmt::format(
            "<polyline{} clip-path=\"url(#{})\" fill=\"none\" stroke=\"{}\" "
            "stroke-width=\"{}\"{} points=\"{}\"/>\n",
            cls, Escape(plot.clip_id), color, s.line_width, dash, points);
      }
      points.clear();
    };
    double last_x = NAN, last_y = NAN, prev_x = NAN, prev_y = NAN;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!Usable(s.x[i], plot.log_x) || !Usable(s.y[i], plot.log_y)) {
        flush();
        last_x = last_y = NAN;
        continue;
      }
      const double x = px(s.x[i]), y = py(s.y[i]);
      if (s.staircase && !points.empty() && std::isfinite(last_y)) {
        points += fmt::format("{:.2f},{:.2f} ", x, last_y);
      }
      points += fmt::format("{:.2f},{:.2f} ", x, y);
      if (s.markers && inside(x, y)) {
        svg += fmt::format("<circle{} cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{}\" fill=\"{}\"/>\n", cls, x,
                           y, s.marker_radius, color);
      }
      prev_x = last_x, prev_y = last_y;
      last_x = x, last_y = y;
    }
    flush();
    if (s.arrow && std::isfinite(last_x) && std::isfinite(prev_x) && inside(last_x, last_y)) {
      const double dx = last_x - prev_x, dy = last_y - prev_y, len = std::hypot(dx, dy);
      if (len > 1e-6) {
        const double ux = dx / len, uy = dy / len, size = 9.0;
        const double bx = last_x - size * ux, by = last_y - size * uy;
        svg += fmt::format(
            "<polygon class=\"arrow\" points=\"{:.2f},{:.2f} {:.2f},{:.2f} {:.2f},{:.2f}\" "
            "fill=\"{}\"/>\n",
            last_x, last_y, bx - 0.45 * size * uy, by + 0.45 * size * ux, bx + 0.45 * size * uy,
            by - 0.45 * size * ux, color);
      }
    }
    if (!s.end_label.empty() && std::isfinite(last_x) && inside(last_x, last_y)) {
      // Above and to the left of the last point, inside the frame, clear of its marker.
      const double tw = TextWidth(s.end_label, 11);
      double tx = last_x - s.marker_radius - 3, ty = last_y - s.marker_radius - 4;
      std::string anchor = "end";
      if (tx - tw < left + 2) tx = last_x + s.marker_radius + 3, anchor = "start";
      if (anchor == "start" && tx + tw > left + pw - 2) tx = left + pw - 2, anchor = "end";
      if (ty - 11 < top + 2) ty = last_y + s.marker_radius + 13;
      svg += fmt::format(
          "<text class=\"end-label\" x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"{}\" fill=\"{}\" "
          "font-size=\"11\">{}</text>\n",
          tx, ty, anchor, color, Escape(s.end_label));
    }
    if (!s.name.empty()) legend.emplace_back(&s, color);
  }
  // Legend to the right of the plot area: each entry's line and marker, then its name.
  double ly = top + 10;
  svg += "<g class=\"legend\">\n";
  for (const auto& [s, color] : legend) {
    if (s->line_width > 0.0) {
      svg += fmt::format(
          "<line x1=\"{0}\" y1=\"{1:.1f}\" x2=\"{2}\" y2=\"{1:.1f}\" stroke=\"{3}\" "
          "stroke-width=\"{4}\"{5}/>\n",
          left + pw + 14, ly, left + pw + 40, color, s->line_width,
          s->dashed ? " stroke-dasharray=\"6 4\"" : "");
    }
    if (s->markers) {
      svg += fmt::format("<circle cx=\"{}\" cy=\"{:.1f}\" r=\"{}\" fill=\"{}\"/>\n", left + pw + 27,
                         ly, s->marker_radius, color);
    }
    svg += fmt::format("<text x=\"{}\" y=\"{:.1f}\">{}</text>\n", left + pw + 46, ly + 4,
                       Escape(s->name));
    ly += 18;
  }
  svg += "</g>\n</svg>\n";
  return svg;
}

void WriteSvgFile(const LinePlot& plot, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(fmt::format("cannot write the plot file '{}'", path));
  out << RenderSvg(plot);
  if (!out) throw InputError(fmt::format("writing the plot file '{}' failed", path));
}

}  // namespace rotorstudy::cli
