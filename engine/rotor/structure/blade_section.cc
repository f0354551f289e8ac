// Wall midlines of the reference blade section on the NACA contour; see blade_section.h.
#include "engine/rotor/structure/blade_section.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"

namespace rotorstudy::rotor {

bool SectionLayout::IsValid(std::string* why) const {
  const OptionCheck check("SectionLayout", why);
  if (!(chord_m > 0.0)) return check.Fail("chord_m", chord_m, "must be > 0 m");
  if (!(thickness_ratio > 0.0 && thickness_ratio < 0.5)) {
    return check.Fail("thickness_ratio", thickness_ratio, "must be in (0, 0.5)");
  }
  if (!(front_web_m > 0.0 && front_web_m < rear_web_m && rear_web_m < chord_m)) {
    return check.FailText("front_web_m/rear_web_m", fmt::format("{}/{}", front_web_m, rear_web_m),
                          fmt::format("must satisfy 0 < front < rear < chord_m = {}", chord_m));
  }
  if (aft_skin_thickness_m < 0.0) {
    return check.Fail("aft_skin_thickness_m", aft_skin_thickness_m, "must be >= 0 m");
  }
  if (aft_skin_thickness_m > 0.0 && !(aft_skin_end_m > rear_web_m && aft_skin_end_m <= chord_m)) {
    return check.Fail(
        "aft_skin_end_m", aft_skin_end_m,
        fmt::format("must be in (rear_web_m, chord_m] = ({}, {}] m", rear_web_m, chord_m));
  }
  if (!(material.youngs_modulus_pa > 0.0 && material.shear_modulus_pa > 0.0 &&
        material.density_kg_m3 > 0.0)) {
    return check.FailText("material.youngs_modulus_pa/shear_modulus_pa/density_kg_m3",
                          fmt::format("{}/{}/{}", material.youngs_modulus_pa,
                                      material.shear_modulus_pa, material.density_kg_m3),
                          "must all be > 0");
  }
  if (filler_density_kg_m3 < 0.0) {
    return check.Fail("filler_density_kg_m3", filler_density_kg_m3, "must be >= 0 kg/m^3");
  }
  if (te_spline_area_m2 < 0.0) {
    return check.Fail("te_spline_area_m2", te_spline_area_m2, "must be >= 0 m^2");
  }
  if (te_spline_area_m2 > 0.0 &&
      !(te_spline_position_m > rear_web_m && te_spline_position_m < chord_m)) {
    return check.Fail(
        "te_spline_position_m", te_spline_position_m,
        fmt::format("must be in (rear_web_m, chord_m) = ({}, {}) m", rear_web_m, chord_m));
  }
  for (std::size_t i = 0; i < fixed_masses.size(); ++i) {
    const FixedMass& fm = fixed_masses[i];
    if (!(fm.mass_kg_m >= 0.0)) {
      return check.Fail(fmt::format("fixed_masses[{}].mass_kg_m", i), fm.mass_kg_m,
                        "must be >= 0 kg/m");
    }
    if (!(fm.chord_position_m >= 0.0 && fm.chord_position_m <= chord_m)) {
      return check.Fail(fmt::format("fixed_masses[{}].chord_position_m", i), fm.chord_position_m,
                        fmt::format("must be on the chord, in [0, {}] m", chord_m));
    }
  }
  if (nose_points < 2) return check.Fail("nose_points", nose_points, "must be >= 2");
  if (box_points < 1) return check.Fail("box_points", box_points, "must be >= 1");
  if (aft_points < 1) return check.Fail("aft_points", aft_points, "must be >= 1");
  return true;
}

BladeSectionModel::BladeSectionModel(const SectionLayout& layout)
    : layout_(layout), airfoil_(layout.chord_m, layout.thickness_ratio) {
  std::string why;
  if (!layout.IsValid(&why)) throw InputError(why);
  envelope_ = airfoil_.Moments(400);
}

namespace {

// Midline point of an upper skin of thickness t whose outer face is the contour at a; the lower
// skin is its mirror image.
Eigen::Vector2d UpperMidline(const SymmetricNacaAirfoil& airfoil, double a, double t) {
  if (a <= 0.0) return Eigen::Vector2d(0.5 * t, 0.0);
  const double slope = airfoil.HalfThicknessSlope(a);
  const double inv = 1.0 / std::sqrt(1.0 + slope * slope);
  // Inward normal of the upper surface is (slope, -1)/sqrt(1 + slope^2).
  return Eigen::Vector2d(a + 0.5 * t * slope * inv, airfoil.HalfThickness(a) - 0.5 * t * inv);
}

// Contour parameter a whose upper midline point has abscissa `target` (bisection).
double ContourParameterAt(const SymmetricNacaAirfoil& airfoil, double target, double t) {
  double lo = 0.0, hi = airfoil.chord();
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (UpperMidline(airfoil, mid, t).x() < target) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// Upper midline points with abscissae from `from` to `to` (both included), `n` intervals, with
// cosine clustering toward `from` when `cluster_start`.
std::vector<Eigen::Vector2d> UpperSkin(const SymmetricNacaAirfoil& airfoil, double from, double to,
                                       int n, double t, bool cluster_start) {
  const double a0 = from <= 0.0 ? 0.0 : ContourParameterAt(airfoil, from, t);
  const double a1 = ContourParameterAt(airfoil, to, t);
  std::vector<Eigen::Vector2d> pts;
  for (int k = 0; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    const double u = cluster_start ? 1.0 - std::cos(0.5 * std::numbers::pi * s) : s;
    Eigen::Vector2d p = UpperMidline(airfoil, a0 + u * (a1 - a0), t);
    if (k == 0 && from > 0.0) p.x() = from;
    if (k == n) p.x() = to;
    if (k > 0 && (p.x() <= pts.back().x() || p.y() <= 0.0)) {
      if (k == n) pts.back() = p;  // keep the end exactly
      continue;
    }
    pts.push_back(p);
  }
  return pts;
}

}  // namespace

ThinWalledSectionInput BladeSectionModel::BuildInput(const SectionDesign& d) const {
  const SectionLayout& L = layout_;
  for (auto [name, value] : {std::pair{"t1_m", d.t1_m}, {"t2_m", d.t2_m}, {"t3_m", d.t3_m}}) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw InputError(OptionMessage(std::string("SectionDesign.") + name, OptionValue(value),
                                     "must be finite and > 0 m"));
    }
  }
  if (!(d.mns_kg_m >= 0.0) || !std::isfinite(d.mns_kg_m)) {
    throw InputError(OptionMessage("SectionDesign.mns_kg_m", OptionValue(d.mns_kg_m),
                                   "must be finite and >= 0 kg/m"));
  }
  const double h1 = 2.0 * airfoil_.HalfThickness(L.front_web_m);
  const double h2 = 2.0 * airfoil_.HalfThickness(L.rear_web_m);
  if (d.t1_m >= 0.5 * std::min(h1, h2)) {
    throw InputError(OptionMessage(
        "SectionDesign.t1_m", OptionValue(d.t1_m),
        fmt::format("the skins must fit in the airfoil depth {} m at the webs", std::min(h1, h2))));
  }

  ThinWalledSectionInput in;
  in.materials = {L.material};
  in.filler_envelope = envelope_;
  in.filler_density_kg_m3 = L.filler_density_kg_m3;
  if (d.mns_kg_m > 0.0) {
    in.point_masses.push_back(PointMass{d.mns_kg_m, true, Eigen::Vector2d::Zero()});
  }
  if (L.te_spline_area_m2 > 0.0) {
    in.booms.push_back(Boom{Eigen::Vector2d(L.te_spline_position_m, 0.0), L.te_spline_area_m2, 0});
  }
  for (const SectionLayout::FixedMass& fm : L.fixed_masses) {
    in.point_masses.push_back(
        PointMass{fm.mass_kg_m, false, Eigen::Vector2d(fm.chord_position_m, 0.0)});
  }

  auto add_node = [&in](const Eigen::Vector2d& p) {
    in.nodes.push_back(p);
    return static_cast<int>(in.nodes.size()) - 1;
  };
  auto add_chain = [&in](const std::vector<int>& nodes, double t, const char* label) {
    for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
      in.walls.push_back(ThinWall{nodes[i], nodes[i + 1], t, 0, 0.0, 0.0, label});
    }
  };
  auto mirror = [](Eigen::Vector2d p) { return Eigen::Vector2d(p.x(), -p.y()); };

  // Box skins x1..x2 (upper and lower), sharing the web junction nodes.
  const std::vector<Eigen::Vector2d> box =
      UpperSkin(airfoil_, L.front_web_m, L.rear_web_m, L.box_points, d.t1_m, false);
  std::vector<int> box_up, box_lo;
  for (const auto& p : box) {
    box_up.push_back(add_node(p));
    box_lo.push_back(add_node(mirror(p)));
  }
  add_chain(box_up, d.t1_m, "box_skin_upper");
  add_chain(box_lo, d.t1_m, "box_skin_lower");
  const int f_up = box_up.front(), f_lo = box_lo.front();
  const int r_up = box_up.back(), r_lo = box_lo.back();

  // Nose skins: from the front web around the leading edge (one shared LE node).
  if (L.nose_cell) {
    const std::vector<Eigen::Vector2d> nose =
        UpperSkin(airfoil_, 0.0, L.front_web_m, L.nose_points, d.t1_m, true);
    const int le = add_node(nose.front());
    std::vector<int> up{le}, lo{le};
    for (std::size_t k = 1; k + 1 < nose.size(); ++k) {
      up.push_back(add_node(nose[k]));
      lo.push_back(add_node(mirror(nose[k])));
    }
    up.push_back(f_up);
    lo.push_back(f_lo);
    add_chain(up, d.t1_m, "nose_skin_upper");
    add_chain(lo, d.t1_m, "nose_skin_lower");
  }

  // Webs (lower -> upper), trimmed by half a skin at each end for the area integrals.
  const double trim = 0.5 * d.t1_m;
  in.walls.push_back(ThinWall{f_lo, f_up, d.t2_m, 0, trim, trim, "front_web"});
  in.walls.push_back(ThinWall{r_lo, r_up, d.t3_m, 0, trim, trim, "rear_web"});

  // Optional aft skins.
  if (L.aft_skin_thickness_m > 0.0) {
    const double t = L.aft_skin_thickness_m;
    const bool closed = L.aft_skin_end_m >= L.chord_m;
    const double end = closed ? L.chord_m : L.aft_skin_end_m;
    std::vector<Eigen::Vector2d> aft;
    const double a_end_param = closed ? L.chord_m : ContourParameterAt(airfoil_, end, t);
    const double a_start_param = ContourParameterAt(airfoil_, L.rear_web_m, t);
    for (int k = 0; k <= L.aft_points; ++k) {
      const double s = static_cast<double>(k) / L.aft_points;
      Eigen::Vector2d p =
          UpperMidline(airfoil_, a_start_param + s * (a_end_param - a_start_param), t);
      if (k == 0) p = in.nodes[r_up];
      if (k > 0 && p.x() <= aft.back().x()) continue;
      if (closed && k == L.aft_points) p = Eigen::Vector2d(L.chord_m, 0.0);
      if (closed && k < L.aft_points && p.y() <= 0.0) continue;
      aft.push_back(p);
    }
    std::vector<int> up{r_up}, lo{r_lo};
    const std::size_t last = closed ? aft.size() - 1 : aft.size();
    for (std::size_t k = 1; k < last; ++k) {
      up.push_back(add_node(aft[k]));
      lo.push_back(add_node(mirror(aft[k])));
    }
    if (closed) {
      const int te = add_node(aft.back());
      up.push_back(te);
      lo.push_back(te);
    }
    add_chain(up, t, "aft_skin_upper");
    add_chain(lo, t, "aft_skin_lower");
  }
  return in;
}

SectionProperties BladeSectionModel::Analyze(const SectionDesign& design) const {
  return AnalyzeThinWalledSection(BuildInput(design));
}

}  // namespace rotorstudy::rotor
