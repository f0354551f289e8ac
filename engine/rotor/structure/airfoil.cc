// NACA four-digit symmetric contour and polygon area moments; see airfoil.h.
#include "engine/rotor/structure/airfoil.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"

namespace rotorstudy::rotor {

namespace {
// Abbott & von Doenhoff, Theory of Wing Sections (1959), Eq. 6.2, closed trailing edge.
constexpr double kA0 = 0.2969;
constexpr double kA1 = -0.1260;
constexpr double kA2 = -0.3516;
constexpr double kA3 = 0.2843;
constexpr double kA4 = -0.1015;
}  // namespace

SymmetricNacaAirfoil::SymmetricNacaAirfoil(double chord_m, double thickness_ratio)
    : chord_(chord_m), thickness_ratio_(thickness_ratio) {
  if (!(chord_m > 0.0)) {
    throw InputError(
        OptionMessage("SymmetricNacaAirfoil.chord_m", OptionValue(chord_m), "must be > 0 m"));
  }
  if (!(thickness_ratio > 0.0 && thickness_ratio < 0.5)) {
    throw InputError(OptionMessage("SymmetricNacaAirfoil.thickness_ratio",
                                   OptionValue(thickness_ratio), "must be in (0, 0.5)"));
  }
}

double SymmetricNacaAirfoil::HalfThickness(double a) const {
  if (a <= 0.0 || a >= chord_) return 0.0;
  const double x = a / chord_;
  const double poly = kA0 * std::sqrt(x) + x * (kA1 + x * (kA2 + x * (kA3 + x * kA4)));
  return 5.0 * thickness_ratio_ * chord_ * poly;
}

double SymmetricNacaAirfoil::HalfThicknessSlope(double a) const {
  const double x = std::clamp(a / chord_, 1e-12, 1.0);
  const double dpoly =
      0.5 * kA0 / std::sqrt(x) + kA1 + x * (2.0 * kA2 + x * (3.0 * kA3 + x * 4.0 * kA4));
  return 5.0 * thickness_ratio_ * dpoly;
}

std::vector<Eigen::Vector2d> SymmetricNacaAirfoil::Contour(int points_per_side) const {
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(2 * points_per_side);
  // Upper surface from the trailing edge (k = 0) to the leading edge, then lower surface back.
  for (int k = 0; k < points_per_side; ++k) {
    const double s = static_cast<double>(k) / points_per_side;
    const double a = chord_ * 0.5 * (1.0 + std::cos(std::numbers::pi * s));
    pts.emplace_back(a, HalfThickness(a));
  }
  for (int k = 0; k < points_per_side; ++k) {
    const double s = static_cast<double>(k) / points_per_side;
    const double a = chord_ * 0.5 * (1.0 - std::cos(std::numbers::pi * s));
    pts.emplace_back(a, -HalfThickness(a));
  }
  return pts;
}

SymmetricNacaAirfoil::AreaMoments SymmetricNacaAirfoil::Moments(int points_per_side) const {
  // The contour runs TE -> upper -> LE -> lower, i.e. counter-clockwise in (a, z).
  return PolygonMoments(Contour(points_per_side));
}

SymmetricNacaAirfoil::AreaMoments PolygonMoments(const std::vector<Eigen::Vector2d>& polygon) {
  // Green's theorem over the edges (Steger 1996, "On the calculation of arbitrary moments of
  // polygons"): exact for straight edges.
  SymmetricNacaAirfoil::AreaMoments m;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = polygon[i];
    const Eigen::Vector2d& q = polygon[(i + 1) % n];
    const double cross = p.x() * q.y() - q.x() * p.y();
    m.area += cross / 2.0;
    m.first_a += cross * (p.x() + q.x()) / 6.0;
    m.first_z += cross * (p.y() + q.y()) / 6.0;
    m.aa += cross * (p.x() * p.x() + p.x() * q.x() + q.x() * q.x()) / 12.0;
    m.zz += cross * (p.y() * p.y() + p.y() * q.y() + q.y() * q.y()) / 12.0;
    m.az += cross *
            (p.x() * q.y() * 2.0 + p.x() * p.y() * 2.0 + q.x() * p.y() * 2.0 + q.x() * q.y() * 2.0 -
             p.x() * q.y() - q.x() * p.y()) /
            24.0;
  }
  return m;
}

}  // namespace rotorstudy::rotor
