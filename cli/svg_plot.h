// A tiny, dependency-free SVG line-plot writer: axes with nice ticks (linear or log), several
// named polylines (straight or as a staircase), markers, arrowheads, a legend that shows each
// entry's line and marker, and an optional note under the title. Axis ranges taken from the data
// get a margin so no point sits on the frame; markers outside an explicit range are left out
// (nothing is drawn outside the frame), lines are clipped to it. Used by every `--plot` and by
// `report`.
#pragma once

#include <string>
#include <vector>

namespace rotorstudy::cli {

struct PlotSeries {
  std::string name;  // legend entry; empty = not in the legend
  std::vector<double> x;
  std::vector<double> y;  // same length as x; non-finite values break the line
  std::string color;      // any SVG colour; empty = next of the default palette
  bool dashed = false;
  bool markers = false;  // small circles at the points
  double line_width = 1.8;
  std::string end_label;   // text written next to the last point (e.g. "4/rev")
  bool staircase = false;  // draw x-then-y steps between points (a Pareto front's attainment)
  bool arrow = false;      // an arrowhead at the last point, along the last segment
  double marker_radius = 3.0;
  std::string css_class;  // class attribute of the series' elements (tests and scripts find them)
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::string note;  // a smaller line under the title (e.g. what is left out)
  std::vector<PlotSeries> series;
  // Axis ranges; lower >= upper means "from the data".
  double x_min = 0.0, x_max = 0.0;
  double y_min = 0.0, y_max = 0.0;
  bool log_x = false;
  bool log_y = false;
  std::string clip_id = "plot-area";
  double right_margin_px = -1.0;  // < 0: wide enough for the legend  // unique per document when
                                  // several plots share one page
  int width_px = 760;
  int height_px = 500;
};

// Viridis-like sequential colour for t in [0, 1] (dark blue → green → yellow), as #rrggbb.
std::string Viridis(double t);
// Escapes &, <, > and " for SVG/HTML text and attributes.
std::string Escape(const std::string& text);

// The SVG document. Points outside the axis ranges are clipped; on a log axis non-positive
// values are dropped. The plot area is the <rect class="frame">.
std::string RenderSvg(const LinePlot& plot);
// Writes RenderSvg to `path`; throws InputError when the file cannot be written.
void WriteSvgFile(const LinePlot& plot, const std::string& path);

}  // namespace rotorstudy::cli
