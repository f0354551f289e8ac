// Carpet geometry and the noise objective; see carpet.h.
#include "engine/rotor/acoustics/carpet.h"

#include <fmt/format.h>

#include <cmath>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/rotor/acoustics/bpf_harmonics.h"

namespace rotorstudy::rotor::acoustics {

bool CarpetOptions::IsValid(std::string* message) const {
  auto fail = [&](const std::string& field, double value, const std::string& rule) {
    if (message != nullptr) {
      *message = OptionMessage("CarpetOptions." + field, fmt::format("{}", value), rule);
    }
    return false;
  };
  if (!(depth_radii > 0.0)) return fail("depth_radii", depth_radii, "must be > 0");
  if (!(half_width_radii > 0.0)) return fail("half_width_radii", half_width_radii, "must be > 0");
  if (points_per_side < 2) return fail("points_per_side", points_per_side, "must be >= 2");
  if (!(std::abs(tilt_about_y_rad) < 1.0)) {
    return fail("tilt_about_y_rad", tilt_about_y_rad, "must be in (-1, 1) rad");
  }
  return true;
}

std::vector<Eigen::Vector3d> CarpetObservers(double rotor_radius, const CarpetOptions& options) {
  std::string message;
  if (!options.IsValid(&message)) throw InputError(message);
  if (!(rotor_radius > 0.0)) {
    throw InputError(
        OptionMessage("CarpetObservers.rotor_radius", OptionValue(rotor_radius), "must be > 0 m"));
  }
  const int n = options.points_per_side;
  const double h = options.half_width_radii * rotor_radius;
  const double ct = std::cos(options.tilt_about_y_rad);
  const double st = std::sin(options.tilt_about_y_rad);
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<std::size_t>(n) * n);
  for (int iy = 0; iy < n; ++iy) {
    for (int ix = 0; ix < n; ++ix) {
      const double x = -h + 2.0 * h * ix / (n - 1);
      const double y = -h + 2.0 * h * iy / (n - 1);
      const double z = -options.depth_radii * rotor_radius;
      points.emplace_back(ct * x - st * z, y, st * x + ct * z);
    }
  }
  return points;
}

Eigen::Vector3d SkidMicrophone(double rotor_radius) {
  return rotor_radius * Eigen::Vector3d(0.3, 0.25, -0.55);
}

double NoiseObjective(const std::vector<double>& bvi_rms, double threshold_db) {
  double sum = 0.0;
  for (double p : bvi_rms) {
    if (p > 0.0 && LevelDb(p) >= threshold_db) sum += p;
  }
  return sum;
}

double NoiseObjectiveSmooth(const std::vector<double>& bvi_rms, double threshold_db,
                            double width_db) {
  if (!(width_db > 0.0)) {
    throw InputError(OptionMessage("NoiseObjectiveSmooth.width_db", fmt::format("{}", width_db),
                                   "must be > 0 dB"));
  }
  double sum = 0.0;
  for (double p : bvi_rms) {
    if (!(p > 0.0)) continue;
    const double z = (LevelDb(p) - threshold_db) / width_db;
    sum += p / (1.0 + std::exp(-z));
  }
  return sum;
}

CarpetMaximum LoudestPoint(const std::vector<double>& bvi_rms) {
  CarpetMaximum best;
  for (std::size_t i = 0; i < bvi_rms.size(); ++i) {
    if (best.index < 0 || bvi_rms[i] > bvi_rms[best.index]) best.index = static_cast<int>(i);
  }
  if (best.index >= 0) best.level_db = LevelDb(bvi_rms[best.index]);
  return best;
}

}  // namespace rotorstudy::rotor::acoustics
