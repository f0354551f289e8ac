// Plots of a rotor evaluation's acoustics for `rotorstudy eval … --plot DIR`, drawn from the
// detail JSON's "noise" object (engine/problem/rotor/rotor_output_stage.cc): the carpet map of
// the BVI level seen from above (x aft to the right, y to starboard — the advancing side — up)
// with the rotor disk, the flight direction and the threshold contour, and one revolution of
// pressure at the skid microphone.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace rotorstudy::cli {

// carpet_bvispl.svg and microphone_pressure.svg as (file name, SVG text). Throws InputError for
// a malformed noise object.
std::vector<std::pair<std::string, std::string>> RenderNoisePlots(const nlohmann::json& noise,
                                                                  const std::string& title);

// The carpet map alone: level_db[iy·n + ix] at (x[ix], y[iy]) in units of R (both increasing,
// n = x.size() = y.size()), cells coloured on a sequential scale with a colour bar in dB, the
// disk outline (radius 1), an arrow for the flight direction (−x) and the contour at
// threshold_db.
std::string RenderCarpetSvg(const std::vector<double>& x, const std::vector<double>& y,
                            const std::vector<double>& level_db, double threshold_db,
                            const std::string& title);

}  // namespace rotorstudy::cli
