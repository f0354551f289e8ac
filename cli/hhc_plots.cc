// Plots of a controlled rotor evaluation; see hhc_plots.h.
#include "cli/hhc_plots.h"

#include <fmt/format.h>

#include <cmath>
#include <tuple>

#include "cli/svg_plot.h"
#include "engine/core/errors.h"

namespace rotorstudy::cli {

namespace {

constexpr const char* kLoads[6] = {"f4x", "f4y", "f4z", "m4x", "m4y", "m4z"};

// The names of the controlled vector's components, in the order of z, and which of them pair
// up as the cos and sin of one quantity (the vibration loads).
struct Component {
  std::string name;
  int first = 0;  // index in z
  int count = 1;  // 2: magnitude of (z[first], z[first + 1])
};

std::vector<Component> ComponentsOf(const std::string& control) {
  std::vector<Component> out;
  int at = 0;
  auto add_vibration = [&] {
    for (int c = 0; c < 6; ++c) out.push_back({kLoads[c], at + 2 * c, 2});
    at += 12;
  };
  auto add_noise = [&] {
    for (int h = 6; h <= 17; ++h) out.push_back({fmt::format("nh{:02d}", h), at++, 1});
  };
  auto add_power = [&] { out.push_back({"j_p / j_p,0", at++, 1}); };
  if (control.rfind("vibration", 0) == 0) add_vibration();
  if (control.find("noise") != std::string::npos) add_noise();
  if (control.find("power") != std::string::npos) add_power();
  return out;
}

// The units of the controlled components (engine/control/rotor_plant.h): the 4/rev loads and
// j_p / j_p,0 are nondimensional, the microphone's harmonics in Pa.
std::string ComponentUnits(const std::string& control) {
  const bool noise = control.find("noise") != std::string::npos;
  const bool other =
      control.rfind("vibration", 0) == 0 || control.find("power") != std::string::npos;
  if (noise && other) return "[-] (loads, power), [Pa] (nh)";
  return noise ? "[Pa]" : "[-]";
}

}  // namespace

std::vector<std::pair<std::string, std::string>> RenderHhcPlots(const nlohmann::json& detail,
                                                                const std::string& title) {
  if (!detail.contains("hhc")) return {};
  std::vector<std::pair<std::string, std::string>> plots;
  try {
    const nlohmann::json& hhc = detail.at("hhc");
    const nlohmann::json& updates = hhc.at("updates");
    const std::string control = hhc.at("control").get<std::string>();
    std::vector<double> k, cost, jv, jp;
    for (const auto& u : updates) {
      k.push_back(u.at("update").get<double>());
      cost.push_back(u.at("cost").get<double>());
      jv.push_back(u.at("j_v").get<double>());
      jp.push_back(u.at("j_p").get<double>());
    }
    if (k.empty()) return {};
    {
      LinePlot plot;
      plot.title = fmt::format("{}: HHC convergence ({})", title, control);
      plot.note = "J normalized to 1 per control vector at update 0; j_v and j_p relative to it";
      plot.x_label = "controller update [-]";
      plot.y_label = "relative value [-]";
      plot.log_y = true;
      plot.clip_id = "hhc-convergence-area";
      auto relative = [](std::vector<double> v) {
        const double v0 = v.front();
        for (double& x : v) x = v0 != 0.0 ? x / v0 : NAN;
        return v;
      };
      for (const auto& [name, y, dashed] :
           {std::tuple{"J (Eq. 7.65)", cost, false}, std::tuple{"j_v / j_v,0", relative(jv), true},
            std::tuple{"j_p / j_p,0", relative(jp), true}}) {
        PlotSeries s;
        s.name = name;
        s.x = k;
        s.y = y;
        s.dashed = dashed;
        s.markers = true;
        s.css_class = "hhc-convergence";
        plot.series.push_back(std::move(s));
      }
      plots.emplace_back("hhc_convergence.svg", RenderSvg(plot));
    }
    {
      LinePlot plot;
      plot.title = fmt::format("{}: controlled components", title);
      plot.note = control.rfind("vibration", 0) == 0
                      ? "4/rev hub loads as magnitudes of their cos/sin pair (nondimensional)"
                      : "components of the controlled vector";
      plot.x_label = "controller update [-]";
      plot.y_label = "|component| " + ComponentUnits(control);
      plot.log_y = true;
      plot.clip_id = "hhc-components-area";
      for (const Component& c : ComponentsOf(control)) {
        PlotSeries s;
        s.name = c.name;
        s.markers = true;
        s.css_class = "hhc-component";
        for (const auto& u : updates) {
          const nlohmann::json& z = u.at("z");
          const double a = z.at(c.first).get<double>();
          const double b = c.count == 2 ? z.at(c.first + 1).get<double>() : 0.0;
          s.x.push_back(u.at("update").get<double>());
          s.y.push_back(std::hypot(a, b));
        }
        plot.series.push_back(std::move(s));
      }
      plots.emplace_back("hhc_components.svg", RenderSvg(plot));
    }
    if (detail.contains("flaps")) {
      LinePlot plot;
      plot.title = fmt::format("{}: converged flap deflection", title);
      plot.x_label = "azimuth psi [deg]";
      plot.y_label = "flap deflection delta_f [deg], trailing edge down positive";
      plot.x_min = 0.0;
      plot.x_max = 360.0;
      plot.clip_id = "flap-deflection-area";
      for (const auto& f : detail.at("flaps")) {
        PlotSeries s;
        s.name = f.at("name").get<std::string>();
        s.y = f.at("deflection_deg").get<std::vector<double>>();
        for (std::size_t i = 0; i < s.y.size(); ++i) s.x.push_back(360.0 * i / s.y.size());
        s.css_class = "flap-deflection";
        plot.series.push_back(std::move(s));
      }
      if (hhc.contains("flap_limit_deg")) {
        const double limit = hhc.at("flap_limit_deg").get<double>();
        for (double sign : {1.0, -1.0}) {
          PlotSeries s;
          s.name = sign > 0 ? fmt::format("limit +/-{:g} deg", limit) : "";
          s.x = {0.0, 360.0};
          s.y = {sign * limit, sign * limit};
          s.color = "#888888";
          s.dashed = true;
          s.line_width = 1.0;
          plot.series.push_back(std::move(s));
        }
      }
      plots.emplace_back("flap_deflection.svg", RenderSvg(plot));
    }
    if (hhc.contains("hub_loads_uncontrolled") && hhc.contains("hub_loads_controlled")) {
      LinePlot plot;
      plot.title = fmt::format("{}: 4/rev hub loads before and after control", title);
      plot.note = "1 F4X, 2 F4Y, 3 F4Z, 4 M4X, 5 M4Y, 6 M4Z (nondimensional as the outputs)";
      plot.x_label = "hub load number [-]";
      plot.y_label = "4/rev magnitude [-]";
      plot.x_min = 0.5;
      plot.x_max = 6.5;
      plot.clip_id = "hhc-hub-loads-area";
      for (const auto& [key, label, dashed] :
           {std::tuple{"hub_loads_uncontrolled", "uncontrolled", true},
            std::tuple{"hub_loads_controlled", "controlled", false}}) {
        PlotSeries s;
        s.name = label;
        s.markers = true;
        s.dashed = dashed;
        s.marker_radius = 4.0;
        s.css_class = "hhc-hub-load";
        for (int c = 0; c < 6; ++c) {
          s.x.push_back(c + 1.0);
          s.y.push_back(hhc.at(key).at(kLoads[c]).get<double>());
        }
        plot.series.push_back(std::move(s));
      }
      plots.emplace_back("hhc_hub_loads.svg", RenderSvg(plot));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("the evaluation's HHC detail is malformed: {}", e.what()));
  }
  return plots;
}

}  // namespace rotorstudy::cli
