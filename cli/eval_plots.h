// Plots of one rotor evaluation for `rotorstudy eval … --plot DIR`, drawn from the result's
// detail JSON (engine/problem/rotor/rotor_evaluator.h): the fixed-frame hub-load histories, the
// blade-tip motion, and disk plots (rotor seen from above, ψ = 0 aft, advancing side right) of the
// strip angle of attack and the inflow ratio.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace rotorstudy::cli {

// Writes hub_forces.svg, hub_moments.svg, tip_deflection.svg, disk_alpha.svg and
// disk_inflow.svg (and, with acoustics, carpet_bvispl.svg and microphone_pressure.svg;
// noise_plots.h) into `directory` (created if needed) and returns their paths, or returns
// nothing when the detail has no forward-flight histories (e.g. a design skipped for a cheap
// constraint). `title` prefixes every plot title. Throws InputError for unparsable JSON or files
// that cannot be written.
std::vector<std::string> WriteEvaluationPlots(const std::string& detail_json,
                                              const std::string& directory,
                                              const std::string& title);

// The same plots as (file name, SVG document) pairs; none without forward-flight histories.
std::vector<std::pair<std::string, std::string>> RenderEvaluationPlots(
    const std::string& detail_json, const std::string& title);

// The disk plot alone: values[j][i] at azimuth psi_deg[j] (uniformly spaced) and radius
// r_over_radius[i] (increasing), as coloured annular sectors with a colour bar; the diverging
// colour map is white at zero whatever the data's range.
std::string RenderDiskSvg(const std::vector<double>& psi_deg,
                          const std::vector<double>& r_over_radius,
                          const std::vector<std::vector<double>>& values, const std::string& title,
                          const std::string& units);

}  // namespace rotorstudy::cli
