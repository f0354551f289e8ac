// Blade stress recovery and the Von Mises margin; see blade_stress.h.
#include "engine/rotor/stress/blade_stress.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"

namespace rotorstudy::rotor {

bool StressOptions::IsValid(std::string* why) const {
  if (!(allowable_pa > 0.0) || !std::isfinite(allowable_pa)) {
    return OptionCheck("StressOptions", why)
        .Fail("allowable_pa", allowable_pa, "must be finite and > 0 Pa");
  }
  return true;
}

StressSection MakeStressSection(double s, const ThinWalledSectionInput& in,
                                const SectionProperties& p) {
  StressSection out;
  out.s = s;
  const WallMaterial& mat = in.materials.empty() ? WallMaterial{} : in.materials.front();
  out.youngs_modulus = mat.youngs_modulus_pa;
  out.shear_modulus = mat.shear_modulus_pa;
  out.ea = p.ea_n;
  out.gj = p.gj_nm2;
  const Eigen::Vector2d sc = p.shear_centre;
  auto point = [&](const Eigen::Vector2d& q, const std::string& label, double t, bool web) {
    out.points.push_back(StressPoint{label, sc.x() - q.x(), q.y() - sc.y(), t, web});
  };
  std::vector<Eigen::Vector2d> upper, lower;
  for (const ThinWall& w : in.walls) {
    const Eigen::Vector2d a = in.nodes[w.node_a], b = in.nodes[w.node_b];
    const bool web = w.label.find("web") != std::string::npos;
    point(a, w.label + ":end_a", w.thickness_m, web);
    point(0.5 * (a + b), w.label + ":mid", w.thickness_m, web);
    point(b, w.label + ":end_b", w.thickness_m, web);
    if (web) {
      out.web_area += (b - a).norm() * w.thickness_m;
    } else {
      out.skin_area += std::abs(b.x() - a.x()) * w.thickness_m;
    }
    // The closed member: nose and box skins (aft skins are open unless they reach the TE).
    if (w.label.rfind("nose_skin", 0) == 0 || w.label.rfind("box_skin", 0) == 0) {
      for (const Eigen::Vector2d& q : {a, b}) (q.y() >= 0.0 ? upper : lower).push_back(q);
    }
  }
  for (const Boom& boom : in.booms) point(boom.position, "spline", 0.0, false);
  // Shoelace area of the loop: upper skins from the leading edge aft, lower skins forward.
  auto by_a = [](const Eigen::Vector2d& l, const Eigen::Vector2d& r) { return l.x() < r.x(); };
  std::sort(upper.begin(), upper.end(), by_a);
  std::sort(lower.begin(), lower.end(), by_a);
  std::vector<Eigen::Vector2d> loop(upper.begin(), upper.end());
  loop.insert(loop.end(), lower.rbegin(), lower.rend());
  double area = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Eigen::Vector2d& u = loop[i];
    const Eigen::Vector2d& v = loop[(i + 1) % loop.size()];
    area += u.x() * v.y() - v.x() * u.y();
  }
  out.enclosed_area = 0.5 * std::abs(area);
  return out;
}

BladeStressResult EvaluateBladeStress(const BladeAeroelasticModel& model,
                                      const std::vector<StressSection>& sections,
                                      const std::vector<double>& psi,
                                      const std::vector<std::vector<double>>& y,
                                      const std::vector<std::vector<BladeRootLoads>>& loads,
                                      const StressOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  const std::vector<double>& node_x = model.modal().node_x;
  if (sections.size() != node_x.size()) {
    throw InputError(fmt::format("EvaluateBladeStress: {} sections for {} FE nodes",
                                 sections.size(), node_x.size()));
  }
  if (y.size() != psi.size() || loads.size() != psi.size()) {
    throw InputError("EvaluateBladeStress: psi, y and section loads differ in size");
  }
  BladeStressResult out;
  out.node_max_von_mises_pa.assign(node_x.size(), 0.0);
  const double length = model.blade_length();
  constexpr double kSide = 1e-7;
  for (std::size_t j = 0; j < psi.size(); ++j) {
    if (static_cast<int>(y[j].size()) != model.num_modes() || loads[j].size() != node_x.size()) {
      throw InputError("EvaluateBladeStress: a record has the wrong size");
    }
    for (std::size_t k = 0; k < node_x.size(); ++k) {
      const StressSection& sec = sections[k];
      const double s = node_x[k] / length;
      // Curvatures of cubic Hermite elements jump at nodes: the mean of both sides.
      const double s_lo = std::max(0.0, s - kSide), s_hi = std::min(1.0, s + kSide);
      const FieldVector f =
          0.5 * (model.FieldAt(s_lo, y[j].data()) + model.FieldAt(s_hi, y[j].data()));
      const double beta = model.PretwistAt(s);
      const double beta_x =
          (model.PretwistAt(std::min(1.0, s + 1e-4)) - model.PretwistAt(std::max(0.0, s - 1e-4))) /
          ((std::min(1.0, s + 1e-4) - std::max(0.0, s - 1e-4)) * length);
      const double phi = f(kFieldPhi), phix = f(kFieldPhix);
      const double c = std::cos(beta + phi), sn = std::sin(beta + phi);
      // Seed Eq. 3.16a (beam_element.h): ε = ε̄ − ηκ_z − ζκ_y + r²χ, ε̄ from the force-summation
      // tension (axial substitution, seed §6.3).
      const double kz = f(kFieldVxx) * c + f(kFieldWxx) * sn;
      const double ky = -f(kFieldVxx) * sn + f(kFieldWxx) * c;
      const double chi = beta_x * phix + 0.5 * phix * phix;
      const BladeRootLoads& l = loads[j][k];
      const double eps0 = l.force.x() / sec.ea;
      const double v_eta = l.force.y() * c + l.force.z() * sn;
      const double v_zeta = -l.force.y() * sn + l.force.z() * c;
      const double torque = sec.gj * phix;
      for (const StressPoint& p : sec.points) {
        const double eps =
            eps0 - p.eta * kz - p.zeta * ky + (p.eta * p.eta + p.zeta * p.zeta) * chi;
        const double sigma = sec.youngs_modulus * eps;
        double tau = 0.0;
        if (p.thickness > 0.0) {
          const double tau_t =
              sec.enclosed_area > 0.0 ? torque / (2.0 * sec.enclosed_area * p.thickness) : 0.0;
          const double area = p.web ? sec.web_area : sec.skin_area;
          const double tau_v = area > 0.0 ? (p.web ? v_zeta : v_eta) / area : 0.0;
          tau = std::abs(tau_t) + std::abs(tau_v);
        }
        // Eqs. 7.10–7.11: σvm² = σxx² + 3(σxη² + σxζ²).
        const double vm = std::sqrt(sigma * sigma + 3.0 * tau * tau);
        out.node_max_von_mises_pa[k] = std::max(out.node_max_von_mises_pa[k], vm);
        if (vm > out.max_von_mises_pa) {
          out.max_von_mises_pa = vm;
          out.critical_s = s;
          out.critical_azimuth_rad = psi[j];
          out.critical_point = p.label;
          out.critical_sigma_xx_pa = sigma;
          out.critical_tau_pa = tau;
        }
      }
    }
  }
  out.margin = out.max_von_mises_pa / options.allowable_pa - 1.0;
  out.ok = std::isfinite(out.margin) && !psi.empty();
  out.message = out.ok ? "" : "no finite stresses";
  return out;
}

}  // namespace rotorstudy::rotor
