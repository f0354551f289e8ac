// Propulsive trim equations; see propulsive_trim.h.
#include "engine/rotor/trim/propulsive_trim.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/core/option_check.h"

namespace rotorstudy::rotor {

bool AircraftParameters::IsValid(std::string* why) const {
  const OptionCheck check("AircraftParameters", why);
  if (!(weight_coefficient > 0.0 && weight_coefficient < 0.05)) {
    return check.Fail("weight_coefficient", weight_coefficient, "must be in (0, 0.05)");
  }
  if (!(fuselage_drag_coefficient >= 0.0) || !std::isfinite(fuselage_drag_coefficient)) {
    return check.Fail("fuselage_drag_coefficient", fuselage_drag_coefficient,
                      "must be finite and >= 0");
  }
  if (!(tail_rotor_arm > 0.0) || !std::isfinite(tail_rotor_arm)) {
    return check.Fail("tail_rotor_arm", tail_rotor_arm, "must be finite and > 0 (R)");
  }
  for (const auto& [field, value] :
       {std::pair{"xfa", xfa}, std::pair{"zfa", zfa}, std::pair{"xfc", xfc}, std::pair{"zfc", zfc},
        std::pair{"tail_rotor_height", tail_rotor_height}}) {
    if (!std::isfinite(value)) return check.Fail(field, value, "must be finite");
  }
  return true;
}

const char* TrimResidualName(int index) {
  static const char* kNames[6] = {"pitch", "roll", "yaw", "vertical", "longitudinal", "lateral"};
  return kNames[index];
}

TrimBalance EvaluateTrimBalance(const HubLoads& hub, double alpha, const TrimFlight& f,
                                const AircraftParameters& a) {
  const double w = f.weight_n, r = f.radius_m, df = f.fuselage_drag_n;
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double cg = std::cos(alpha - f.flight_path_angle),
               sg = std::sin(alpha - f.flight_path_angle);
  TrimBalance out;
  // Yaw (Eq. 6.38c) gives Tt; the lateral force (6.38f, corrected) gives φR. The weight's roll
  // term XFC·W·cosαR·sinφR couples them; solve the 2×2 linear system in (Tt, sinφR).
  //   M_z − XFC·R·W·cα·sφ + Xt·R·Tt = 0,   Y − W·cα·sφ + Tt = 0.
  // Cramer on [[Xt R, −XFC R W cα], [1, −W cα]] [Tt, sφ] = [−M_z, −Y]; the determinant
  // −W R cα (Xt − XFC) is nonzero for a tail rotor aft of the c.g. and |αR| < 90°.
  const double a11 = a.tail_rotor_arm * r, a12 = -a.xfc * r * w * ca;
  const double a21 = 1.0, a22 = -w * ca;
  const double b1 = -hub.moment.z(), b2 = -hub.force.y();
  const double d = a11 * a22 - a12 * a21;
  const double tt = (b1 * a22 - a12 * b2) / d;
  double sphi = (a11 * b2 - a21 * b1) / d;
  sphi = std::clamp(sphi, -1.0, 1.0);
  const double phi = std::asin(sphi), cphi = std::cos(phi);
  out.tail_thrust_n = tt;
  out.roll = phi;
  const double zt = a.tail_rotor_height, xt = a.tail_rotor_arm;
  // Moments of the weight at (XFC, 0, −ZFC)R, the drag at (XFA, 0, −ZFA)R and the tail rotor at
  // (Xt, 0, Zt)R about the hub, with W = −W(sα cφ, cα sφ, cα cφ) and Df = Df(cγ, 0, −sγ),
  // γ = αR − θFP (seed Eqs. 6.38a–f, small-angle weight components as printed).
  const double pitch = hub.moment.y() + w * r * (a.zfc * sa * cphi + a.xfc * ca * cphi) -
                       df * r * (a.zfa * cg - a.xfa * sg);
  const double roll = hub.moment.x() - a.zfc * r * w * ca * sphi - zt * r * tt;
  const double yaw = hub.moment.z() - a.xfc * r * w * ca * sphi + xt * r * tt;
  const double vertical = hub.force.z() - w * ca * cphi - df * sg;
  const double longitudinal = hub.force.x() - w * sa * cphi + df * cg;
  const double lateral = hub.force.y() - w * ca * sphi + tt;
  out.residuals = {pitch / (w * r), roll / (w * r),   yaw / (w * r),
                   vertical / w,    longitudinal / w, lateral / w};
  return out;
}

}  // namespace rotorstudy::rotor
