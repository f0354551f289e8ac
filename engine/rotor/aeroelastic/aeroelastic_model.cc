// The coupled blade model: kinematics, strip loads, apparent mass, modal forces, root loads; see
// aeroelastic_model.h.
#include "engine/rotor/aeroelastic/aeroelastic_model.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/rotor/aero/section_frames.h"

namespace rotorstudy::rotor {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Tde of seed Eq. 2.14 to first order in the slopes, exact in the total twist β + φ (c, s its
// cosine and sine): rows are the deformed axes (x', η, ζ) in element (B) components.
void DeformedFrame(double vx, double wx, double c, double s, double* t) {
  t[0] = 1.0;
  t[1] = vx;
  t[2] = wx;
  t[3] = -vx * c - wx * s;
  t[4] = c;
  t[5] = s;
  t[6] = vx * s - wx * c;
  t[7] = -s;
  t[8] = c;
}

// dTde/dt for slope rates (vx_dot, wx_dot) and twist rate.
void DeformedFrameRate(double vx, double wx, double c, double s, double vx_dot, double wx_dot,
                       double twist_dot, double* t) {
  t[0] = 0.0;
  t[1] = vx_dot;
  t[2] = wx_dot;
  t[3] = -vx_dot * c - wx_dot * s + twist_dot * (vx * s - wx * c);
  t[4] = -s * twist_dot;
  t[5] = c * twist_dot;
  t[6] = vx_dot * s - wx_dot * c + twist_dot * (vx * c + wx * s);
  t[7] = -c * twist_dot;
  t[8] = -s * twist_dot;
}

Vec3 Apply(const double* t, const Vec3& v) {
  return Vec3(t[0] * v.x() + t[1] * v.y() + t[2] * v.z(),
              t[3] * v.x() + t[4] * v.y() + t[5] * v.z(),
              t[6] * v.x() + t[7] * v.y() + t[8] * v.z());
}

Vec3 ApplyTransposed(const double* t, const Vec3& v) {
  return Vec3(t[0] * v.x() + t[3] * v.y() + t[6] * v.z(),
              t[1] * v.x() + t[4] * v.y() + t[7] * v.z(),
              t[2] * v.x() + t[5] * v.y() + t[8] * v.z());
}

// Generalised field force of a body acceleration field a(y, z) = a0 + y·ay + z·az per unit mass
// over a section with mass moments (m, my, mz, iyy, izz, iyz) in B: ∫ρ Dᵀ a dA with the linear
// section-point map D of SectionInertia (rotary terms included).
FieldVector BodyForce(const Vec3& a0, const Vec3& ay, const Vec3& az, double m, double my,
                      double mz, double iyy, double izz, double iyz) {
  const Vec3 b0 = m * a0 + my * ay + mz * az;
  const Vec3 by = my * a0 + iyy * ay + iyz * az;
  const Vec3 bz = mz * a0 + iyz * ay + izz * az;
  FieldVector f = FieldVector::Zero();
  f(kFieldU) = b0.x();
  f(kFieldV) = b0.y();
  f(kFieldW) = b0.z();
  f(kFieldPhi) = by.z() - bz.y();
  f(kFieldVx) = -by.x();
  f(kFieldWx) = -bz.x();
  return f;
}

}  // namespace

struct BladeAeroelasticModel::Frame {
  double theta = 0.0, theta_dot = 0.0, theta_ddot = 0.0;
  Vec3 k = Vec3::Zero(), k_dot = Vec3::Zero();
  Vec3 root = Vec3::Zero(), root_dot = Vec3::Zero();
  Vec3 omega = Vec3::Zero(), alpha = Vec3::Zero();  // ω_B, dω_B/dt used by the structure
  Vec3 omega_full = Vec3::Zero(), alpha_full = Vec3::Zero();
  Mat3 tbr = Mat3::Identity(), tbr_dot = Mat3::Zero();
  std::array<double, 6> c{};
  double cos_psi = 1.0, sin_psi = 0.0;
};

double BladeControls::Pitch(double psi) const {
  return collective + cyclic_cos * std::cos(psi) + cyclic_sin * std::sin(psi);
}
double BladeControls::PitchPsi(double psi) const {
  return -cyclic_cos * std::sin(psi) + cyclic_sin * std::cos(psi);
}
double BladeControls::PitchPsi2(double psi) const {
  return -cyclic_cos * std::cos(psi) - cyclic_sin * std::sin(psi);
}

bool AeroelasticOptions::IsValid(std::string* why) const {
  const OptionCheck check("AeroelasticOptions", why);
  StripAeroOptions strip;
  strip.profile_drag = profile_drag;
  strip.air_density = air_density;
  strip.speed_of_sound = speed_of_sound;
  strip.dynamic_stall = dynamic_stall;
  strip.onera = onera;
  if (num_strips < 2 || num_strips > 200) {
    return check.Fail("num_strips", num_strips, "must be in [2, 200]");
  }
  if (!(root_cutout >= 0.0 && root_cutout < 0.9)) {
    return check.Fail("root_cutout", root_cutout, "must be in [0, 0.9) (r/R)");
  }
  if (!(lift_curve_slope > 0.0) || !std::isfinite(lift_curve_slope)) {
    return check.Fail("lift_curve_slope", lift_curve_slope, "must be finite and > 0");
  }
  // The strip options carry these fields; their message names StripAeroOptions.
  if (!strip.IsValid(why)) return false;
  const std::string flap_why = CheckFlapLayout(flaps, root_cutout);
  if (!flap_why.empty()) {
    if (why != nullptr) *why = flap_why;
    return false;
  }
  for (double b : strip_breaks) {
    if (!(b > root_cutout && b < 1.0)) {
      return check.Fail("strip_breaks", b, fmt::format("must be in ({}, 1) (r/R)", root_cutout));
    }
  }
  for (const auto& [name, ratio] : modal_damping) {
    if (!(ratio >= 0.0 && ratio < 1.0)) {
      return check.Fail(fmt::format("modal_damping[{}]", name), ratio, "must be in [0, 1)");
    }
  }
  return true;
}

BladeAeroelasticModel::BladeAeroelasticModel(const BladeAnalysis& blade, double chord_m,
                                             const AeroelasticOptions& options,
                                             std::function<double(double)> ref_axis)
    : blade_(blade), options_(options), chord_(chord_m) {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError(why);
  if (!blade_.ok || blade_.fe == nullptr) {
    throw InputError("BladeAeroelasticModel needs an analysed blade: " + blade_.message);
  }
  const ModalModel& mm = blade_.modal;
  n_ = mm.num_modes();
  if (n_ < 1 || n_ > kMaxModes || mm.gauss_points.empty()) {
    throw InputError(fmt::format(
        "BladeAeroelasticModel needs a modal model with 1..{} modes (got {} modes); build it "
        "with BladeAnalysisOptions::build_modal_model",
        kMaxModes, n_));
  }
  if (!(chord_m > 0.0)) {
    throw InputError(
        OptionMessage("BladeAeroelasticModel.chord_m", OptionValue(chord_m), "must be > 0 m"));
  }
  const BladeDefinition& def = blade_.fe->blade();
  omega_ = def.rotor_speed_rad_s;
  e1_ = def.root_offset_m;
  length_ = def.length_m;
  radius_ = e1_ + length_;
  precone_ = def.precone_rad;
  if (!(omega_ > 0.0)) {
    throw InputError(OptionMessage("BladeDefinition.rotor_speed_rad_s", OptionValue(omega_),
                                   "BladeAeroelasticModel needs a rotor speed > 0 rad/s"));
  }
  {
    BladeDefinition zero = def;
    zero.pitch_rad = 0.0;
    root0_ = zero.RootPositionB();
  }

  frozen_.assign(n_, false);
  for (const std::string& name : options_.frozen_modes) {
    const int k = ModeIndex(name);
    if (k < 0) {
      throw InputError(OptionMessage("AeroelasticOptions.frozen_modes", OptionValue(name),
                                     "the modal model has no mode of this name"));
    }
    frozen_[k] = true;
  }

  // Modal matrices in fixed-size storage.
  mass_ = mm.mass;
  k_el_ = mm.elastic_stiffness;
  damping_ = ModalMatrix::Zero(n_, n_);
  for (const auto& [name, ratio] : options_.modal_damping) {
    const int k = ModeIndex(name);
    if (k < 0) continue;  // a selection without that mode
    damping_(k, k) = 2.0 * ratio * mm.modes[k].frequency_rad_s * mm.mass(k, k);
  }
  for (int k = 0; k < 6; ++k) {
    k_rot_[k] = mm.rotational_stiffness[k];
    k_prestress_[k] = mm.prestress_stiffness_basis[k];
    f_static_[k] = mm.static_load_basis[k];
    f_prestress_[k] = mm.prestress_force_basis[k];
  }
  for (int i = 0; i < 3; ++i) gyro_[i] = mm.gyroscopic_basis[i];

  // Gauss points with their mass moments in B.
  const auto& fe_gauss = blade_.fe->gauss_points();
  if (fe_gauss.size() != mm.gauss_points.size()) {
    throw InputError("BladeAeroelasticModel: FE and modal Gauss points differ");
  }
  uniform_force_ = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxModes, 3>::Zero(n_, 3);
  euler_force_ = uniform_force_;
  for (std::size_t g = 0; g < mm.gauss_points.size(); ++g) {
    const ModalModel::GaussPoint& mg = mm.gauss_points[g];
    GaussData d;
    d.x = mg.x_m;
    d.weight = mg.weight_m;
    d.phi = mg.phi;
    d.energy = mg.strain_energy;
    d.tension_basis = mg.tension_basis;
    d.ea = mg.ea_n;
    const BeamSection& s = fe_gauss[g].section;
    const double c = std::cos(fe_gauss[g].twist_rad), sn = std::sin(fe_gauss[g].twist_rad);
    d.m = s.mass_kg_m;
    d.my = c * s.m_eta_kg - sn * s.m_zeta_kg;
    d.mz = sn * s.m_eta_kg + c * s.m_zeta_kg;
    d.iyy = c * c * s.m_eta2_kgm - 2 * c * sn * s.m_eta_zeta_kgm + sn * sn * s.m_zeta2_kgm;
    d.izz = sn * sn * s.m_eta2_kgm + 2 * c * sn * s.m_eta_zeta_kgm + c * c * s.m_zeta2_kgm;
    d.iyz = c * sn * (s.m_eta2_kgm - s.m_zeta2_kgm) + (c * c - sn * sn) * s.m_eta_zeta_kgm;
    const Vec3 x_ea = root0_ + Vec3(d.x, 0.0, 0.0);
    for (int j = 0; j < 3; ++j) {
      const Vec3 e = Vec3::Unit(j);
      const FieldVector fu =
          BodyForce(e, Vec3::Zero(), Vec3::Zero(), d.m, d.my, d.mz, d.iyy, d.izz, d.iyz);
      // a(y, z) = −α × (X + y e2 + z e3) for α = e_j.
      const FieldVector fe =
          BodyForce(x_ea.cross(e), Vec3::UnitY().cross(e), Vec3::UnitZ().cross(e), d.m, d.my, d.mz,
                    d.iyy, d.izz, d.iyz);
      uniform_force_.col(j) += d.weight * (d.phi.transpose() * fu);
      euler_force_.col(j) += d.weight * (d.phi.transpose() * fe);
    }
    gauss_.push_back(std::move(d));
  }
  tail_ = mm.tail_integral;
  const int ng = static_cast<int>(gauss_.size());
  ga_.resize(ng);
  gb_.resize(ng);
  gw_.resize(ng);
  gdot_.resize(ng);
  sdot_.resize(ng);
  for (int g = 0; g < ng; ++g) gw_(g) = gauss_[g].weight;

  // Aerodynamic strips.
  const int ns = options_.num_strips;
  const double r0 = options_.root_cutout * radius_;
  if (r0 < e1_) {
    throw InputError(OptionMessage(
        "AeroelasticOptions.root_cutout", OptionValue(options_.root_cutout),
        fmt::format("r = {:.4g} m lies inboard of the blade root at e1 = {:.4g} m", r0, e1_)));
  }
  std::vector<double> bounds(ns + 1);
  for (int k = 0; k <= ns; ++k) {
    const double t = static_cast<double>(k) / ns;
    const double f =
        options_.spacing == StripSpacing::kUniform ? t : std::sin(0.5 * std::numbers::pi * t);
    bounds[k] = r0 + (radius_ - r0) * f;
  }
  // Flap edges and extra breaks become strip boundaries, so that a strip is flapped or not.
  std::vector<double> breaks = options_.strip_breaks;
  for (const TrailingEdgeFlap& flap : options_.flaps) {
    breaks.push_back(flap.inner());
    breaks.push_back(flap.outer());
  }
  if (!breaks.empty()) {
    for (double b : breaks) {
      if (b * radius_ > r0 && b * radius_ < radius_) bounds.push_back(b * radius_);
    }
    std::sort(bounds.begin(), bounds.end());
    bounds.erase(std::unique(bounds.begin(), bounds.end(),
                             [&](double a, double b) { return b - a < 1e-9 * radius_; }),
                 bounds.end());
  }
  const int num_strips = static_cast<int>(bounds.size()) - 1;
  JonesRfaOptions rfa;
  rfa.lift_curve_slope = options_.lift_curve_slope;
  rfa.prandtl_glauert = options_.prandtl_glauert;
  rfa.mach_scaled_lags = options_.mach_scaled_lags;
  rfa.lag_set = options_.rfa_lag_set;
  const RfaModel rfa_model = RfaModel::JonesTheodorsen(rfa);
  StripAeroOptions sa;
  sa.attached_flow = options_.attached_flow;
  sa.dynamic_stall = options_.dynamic_stall;
  sa.reverse_flow = options_.reverse_flow;
  sa.profile_drag = options_.profile_drag;
  sa.air_density = options_.air_density;
  sa.speed_of_sound = options_.speed_of_sound;
  sa.onera = options_.onera;
  int offset = 2 * n_;
  for (int i = 0; i < num_strips; ++i) {
    AeroStrip st;
    st.r_lower_m = bounds[i];
    st.r_upper_m = bounds[i + 1];
    st.r_m = 0.5 * (bounds[i] + bounds[i + 1]);
    st.x_m = st.r_m - e1_;
    st.width_m = bounds[i + 1] - bounds[i];
    const double s = st.x_m / length_;
    st.twist_rad = def.twist.Value(s);
    StripSection section;
    section.semichord = 0.5 * chord_;
    section.reference_axis_aft_of_quarter_chord = ref_axis ? ref_axis(s) : 0.0;
    for (std::size_t k = 0; k < options_.flaps.size(); ++k) {
      const TrailingEdgeFlap& flap = options_.flaps[k];
      const double r = st.r_m / radius_;
      if (r > flap.inner() && r < flap.outer()) st.flap = static_cast<int>(k);
    }
    if (st.flap < 0) {
      aero_.emplace_back(section, rfa_model, sa);
    } else {
      // Theodorsen–Garrick plain-flap columns (NACA Rep. 496) on the strip's chord: the blade
      // chord for a plain flap, the chord extended by the servo flap behind the trailing edge
      // (PHYSICS.md §2.5 [REC]); hinge c = 1 − 2 c_f / c in semichords aft of mid-chord.
      const TrailingEdgeFlap& flap = options_.flaps[st.flap];
      const double cf = flap.chord_fraction * chord_;
      const bool servo = flap.kind == FlapKind::kServo;
      const double strip_chord = servo ? chord_ + cf : chord_;
      const double d = section.reference_axis_aft_of_quarter_chord;
      section.semichord = 0.5 * strip_chord;
      section.reference_axis_aft_of_quarter_chord = d - 0.25 * (strip_chord - chord_);
      section.flapped = true;
      JonesRfaOptions flap_rfa = rfa;
      flap_rfa.plain_flap = true;
      flap_rfa.flap_hinge = 1.0 - 2.0 * cf / strip_chord;
      aero_.emplace_back(section, RfaModel::JonesTheodorsen(flap_rfa), sa);
      // Hinge: at (1 − c_f/c_b) c_b (plain) or the trailing edge (servo) from the leading edge;
      // the elastic axis lies at c_b/4 + d. Inertia about the c.g.: c_f²/12 radius of gyration
      // squared (a uniform plate; the seed gives only the mass, PHYSICS.md §3 item 22).
      st.flap_hinge_aft_m = strip_chord - cf - (0.25 * chord_ + d);
      st.flap_cg_aft_of_hinge_m = flap.cg_fraction * cf;
      st.flap_mass_kg_m = flap.mass_kg_m;
      st.flap_inertia_kg_m = flap.mass_kg_m * cf * cf / 12.0;
    }
    st.state_offset = offset;
    st.num_states = aero_.back().StateSize();
    offset += st.num_states;
    strips_.push_back(st);
    StripData data;
    data.phi = mm.FieldShapes(s);
    strip_data_.push_back(std::move(data));
  }
  state_size_ = offset;
  tip_phi_ = mm.FieldShapes(1.0);
  for (double x : mm.node_x) node_phi_.push_back(mm.FieldShapes(x / length_));
  scratch_.resize(num_strips);
  for (auto& sc : scratch_) {
    sc.accel_map.setZero(3, n_);
    sc.force_map.setZero(n_, 3);
    sc.flap_map.setZero(3, n_);
  }
}

int BladeAeroelasticModel::ModeIndex(const std::string& name) const {
  for (int k = 0; k < blade_.modal.num_modes(); ++k) {
    if (blade_.modal.modes[k].Name() == name) return k;
  }
  return -1;
}

std::vector<StallSwitch> BladeAeroelasticModel::AttachedSwitches() const {
  return std::vector<StallSwitch>(strips_.size());
}

BladeSnapshot BladeAeroelasticModel::MakeSnapshot() const {
  BladeSnapshot s;
  s.y_psi2 = ModalVector::Zero(n_);
  s.tip_deflection.setZero();
  s.strips.resize(strips_.size());
  s.section_loads.resize(node_phi_.size());
  s.flaps.resize(options_.flaps.size());
  return s;
}

FieldVector BladeAeroelasticModel::FieldAt(double s, const double* y) const {
  const Eigen::Map<const Eigen::VectorXd> yv(y, n_);
  return blade_.modal.FieldShapes(s) * yv;
}

void BladeAeroelasticModel::MakeFrame(double psi, const BladeControls& controls, Frame* fr) const {
  fr->cos_psi = std::cos(psi);
  fr->sin_psi = std::sin(psi);
  fr->theta = controls.Pitch(psi);
  fr->theta_dot = omega_ * controls.PitchPsi(psi);
  fr->theta_ddot = omega_ * omega_ * controls.PitchPsi2(psi);
  const double sb = std::sin(precone_), cb = std::cos(precone_);
  const double st = std::sin(fr->theta), ct = std::cos(fr->theta);
  fr->k = Vec3(sb, st * cb, ct * cb);
  fr->k_dot = fr->theta_dot * Vec3(0.0, ct * cb, -st * cb);
  fr->root = e1_ * Vec3(cb, -st * sb, -ct * sb);
  fr->root_dot = e1_ * fr->theta_dot * Vec3(0.0, -ct * sb, st * sb);
  fr->omega_full = omega_ * fr->k + fr->theta_dot * Vec3::UnitX();
  fr->alpha_full =
      fr->theta_ddot * Vec3::UnitX() + fr->theta_dot * omega_ * Vec3(0.0, fr->k.z(), -fr->k.y());
  if (options_.pitch_inertia) {
    fr->omega = fr->omega_full;
    fr->alpha = fr->alpha_full;
  } else {
    fr->omega = omega_ * fr->k;
    fr->alpha.setZero();
  }
  Mat3 rx, rx_d, ry;
  rx << 1, 0, 0, 0, ct, st, 0, -st, ct;
  rx_d << 0, 0, 0, 0, -st, ct, 0, -ct, -st;
  ry << cb, 0, sb, 0, 1, 0, -sb, 0, cb;
  fr->tbr = rx * ry;
  fr->tbr_dot = fr->theta_dot * rx_d * ry;
  for (int k = 0; k < 6; ++k) fr->c[k] = CentrifugalCoefficient(fr->omega, k);
}

void BladeAeroelasticModel::StripKinematics(const Frame& fr, int i, double psi,
                                            const ModalVector& y, const ModalVector& ydot,
                                            const FlightInputs& flight) const {
  const AeroStrip& st = strips_[i];
  const ModeFields& phi = strip_data_[i].phi;
  StripScratch& sc = scratch_[i];
  const FieldVector f = phi * y;
  const FieldVector fd = phi * ydot;
  const Vec3 r_rel(st.x_m + f(kFieldU), f(kFieldV), f(kFieldW));
  const Vec3 d_dot(fd(kFieldU), fd(kFieldV), fd(kFieldW));
  const Vec3 pos = fr.root + r_rel;
  sc.position = pos;
  // Inertial velocity of the elastic-axis point and its B-component derivative without d̈.
  const Vec3 v = d_dot + omega_ * fr.k.cross(pos) + fr.theta_dot * Vec3::UnitX().cross(r_rel);
  const Vec3 v_dot_known = omega_ * fr.k_dot.cross(pos) + omega_ * fr.k.cross(fr.root_dot) +
                           (omega_ * fr.k + fr.theta_dot * Vec3::UnitX()).cross(d_dot) +
                           fr.theta_ddot * Vec3::UnitX().cross(r_rel);
  // Air velocity (seed Eq. 4.68) in R, its derivative, then in B.
  Vec3 lam, dlam;
  flight.inflow.Evaluate(psi, i, st.r_m / radius_, &lam, &dlam);
  const double cp = fr.cos_psi, sp = fr.sin_psi;
  const double mu = flight.advance_ratio;
  const double vt = omega_ * radius_;
  const Vec3 va_r = vt * Vec3(mu * cp + lam.x(), -mu * sp + lam.y(), lam.z());
  const Vec3 va_r_dot = vt * omega_ * Vec3(-mu * sp + dlam.x(), -mu * cp + dlam.y(), dlam.z());
  const Vec3 va = fr.tbr * va_r;
  const Vec3 va_dot = fr.tbr_dot * va_r + fr.tbr * va_r_dot;
  sc.inflow_ratio = -lam.z();
  const Vec3 w = v - va;
  const Vec3 w_dot = v_dot_known - va_dot;
  const double twist = st.twist_rad + f(kFieldPhi);
  const double ctw = std::cos(twist), stw = std::sin(twist);
  double* t = sc.tde;
  DeformedFrame(f(kFieldVx), f(kFieldWx), ctw, stw, t);
  double t_dot[9];
  DeformedFrameRate(f(kFieldVx), f(kFieldWx), ctw, stw, fd(kFieldVx), fd(kFieldWx), fd(kFieldPhi),
                    t_dot);
  const Vec3 ud = Apply(t, w);
  const Vec3 ud_dot = Apply(t_dot, w) + Apply(t, w_dot);
  const double theta = fr.theta + twist;
  const double theta_dot = fr.theta_dot + fd(kFieldPhi);
  const double c = std::cos(theta), s = std::sin(theta);
  StripMotion& m = sc.motion;
  m.u_t = ud.y() * c - ud.z() * s;
  m.u_p = ud.y() * s + ud.z() * c;
  m.u_t_dot = ud_dot.y() * c - ud_dot.z() * s - theta_dot * m.u_p;
  m.u_p_dot = ud_dot.y() * s + ud_dot.z() * c + theta_dot * m.u_t;
  m.pitch = theta;
  m.pitch_rate = theta_dot;
  m.pitch_accel = fr.theta_ddot;
  m.flap = m.flap_rate = m.flap_accel = 0.0;
  if (st.flap >= 0) {
    // Prescribed input of seed Eq. 7.64, d/dt = Ω d/dψ.
    const FlapHarmonics& input = options_.flaps[st.flap].input;
    m.flap = input.Deflection(psi);
    m.flap_rate = omega_ * input.Rate(psi);
    m.flap_accel = omega_ * omega_ * input.Accel(psi);
  }
  m.in_reverse_flow = InReverseFlow(st.x_m, psi, mu, radius_, e1_);
  // ∂(U̇T, U̇P, θ̈)/∂ÿ: d̈ enters U̇' through Tde·[Φu; Φv; Φw].
  for (int j = 0; j < n_; ++j) {
    const Vec3 col(phi(kFieldU, j), phi(kFieldV, j), phi(kFieldW, j));
    const Vec3 tc = Apply(t, col);
    sc.accel_map(0, j) = tc.y() * c - tc.z() * s;
    sc.accel_map(1, j) = tc.y() * s + tc.z() * c;
    sc.accel_map(2, j) = phi(kFieldPhi, j);
    // Generalised force per unit (q'x, p'η, p'ζ) (seed Eqs. 4.79–4.80 and virtual work with
    // δΘ = (δφ, −δw', δv')).
    sc.force_map(j, 0) =
        st.width_m * (t[0] * phi(kFieldPhi, j) - t[1] * phi(kFieldWx, j) + t[2] * phi(kFieldVx, j));
    sc.force_map(j, 1) =
        st.width_m * (t[3] * phi(kFieldU, j) + t[4] * phi(kFieldV, j) + t[5] * phi(kFieldW, j));
    sc.force_map(j, 2) =
        st.width_m * (t[6] * phi(kFieldU, j) + t[7] * phi(kFieldV, j) + t[8] * phi(kFieldW, j));
  }
  if (st.flap >= 0) FlapKinematics(fr, i, v, v_dot_known, fd);
}

// The flap as a rigid body hinged to the section (seed §3.5: its inertial loads as external
// work): c.g. at ρ = Tdeᵀ(0, −X_H − x_g cos δ, −x_g sin δ) from the elastic axis, acceleration
// a_ea + ω̇_s×ρ + ω_s×(ω_s×ρ) + 2ω_s×ρ̇ + ρ̈ with ω_s = ω_B + φ̇ e_x (as RootLoads does for the
// blade's own mass), ρ̇, ρ̈ the motion relative to the section from δ(t).
void BladeAeroelasticModel::FlapKinematics(const Frame& fr, int i, const Vec3& v,
                                           const Vec3& v_dot_known, const FieldVector& fd) const {
  const AeroStrip& st = strips_[i];
  StripScratch& sc = scratch_[i];
  const StripMotion& m = sc.motion;
  const double xg = st.flap_cg_aft_of_hinge_m;
  const double cd = std::cos(m.flap), sd = std::sin(m.flap);
  const double rate = m.flap_rate, acc = m.flap_accel;
  const double* t = sc.tde;
  const Vec3 rho = ApplyTransposed(t, Vec3(0.0, -(st.flap_hinge_aft_m + xg * cd), -xg * sd));
  const Vec3 rho_dot = ApplyTransposed(t, Vec3(0.0, xg * sd * rate, -xg * cd * rate));
  const Vec3 rho_ddot = ApplyTransposed(
      t, Vec3(0.0, xg * (sd * acc + cd * rate * rate), xg * (-cd * acc + sd * rate * rate)));
  const Vec3 ex = Vec3::UnitX();
  const Vec3 ws = fr.omega_full + fd(kFieldPhi) * ex;
  const Vec3 ws_dot = fr.alpha_full + fd(kFieldPhi) * fr.omega_full.cross(ex);
  const Vec3 a_ea = v_dot_known + fr.omega_full.cross(v);
  sc.flap_rho = rho;
  sc.flap_rho_hinge = ApplyTransposed(t, Vec3(0.0, -st.flap_hinge_aft_m, 0.0));
  sc.flap_accel_known =
      a_ea + ws_dot.cross(rho) + ws.cross(ws.cross(rho)) + 2.0 * ws.cross(rho_dot) + rho_ddot;
  sc.flap_rot_accel_known = ws_dot.x() + acc;
  // ∂a_cg/∂ÿ_j = Φd_j + Θ_j × ρ with Θ_j = (Φφ, −Φw', Φv'): the virtual displacement of the
  // c.g. (the same map gives the generalised force, so the added mass is symmetric).
  const ModeFields& phi = strip_data_[i].phi;
  for (int j = 0; j < n_; ++j) {
    const Vec3 theta(phi(kFieldPhi, j), -phi(kFieldWx, j), phi(kFieldVx, j));
    sc.flap_map.col(j) = Vec3(phi(kFieldU, j), phi(kFieldV, j), phi(kFieldW, j)) + theta.cross(rho);
  }
}

void BladeAeroelasticModel::FlapInertialLoad(int i, const ModalVector& yddot, Vec3* force,
                                             double* moment_x) const {
  const AeroStrip& st = strips_[i];
  const StripScratch& sc = scratch_[i];
  const ModeFields& phi = strip_data_[i].phi;
  *force = -st.flap_mass_kg_m * (sc.flap_accel_known + sc.flap_map * yddot);
  *moment_x = -st.flap_inertia_kg_m * (sc.flap_rot_accel_known + phi.row(kFieldPhi) * yddot);
}

void BladeAeroelasticModel::Core(double psi, const double* state, const BladeControls& controls,
                                 const FlightInputs& flight, const StallSwitch* switches,
                                 double* dstate, ModalVector* yddot_out, Frame* frame) const {
  Frame& fr = *frame;
  MakeFrame(psi, controls, &fr);
  const Eigen::Map<const Eigen::VectorXd> y_map(state, n_);
  const Eigen::Map<const Eigen::VectorXd> yp_map(state + n_, n_);
  const ModalVector y = y_map;
  const ModalVector ydot = omega_ * yp_map;

  // Structure: M ÿ + g_s = Q (ModalModel equations plus the pitch-inertia body forces).
  ModalMatrix k = k_el_;
  ModalMatrix gmat = damping_;
  ModalVector f_static = ModalVector::Zero(n_);
  for (int j = 0; j < 6; ++j) {
    k.noalias() += fr.c[j] * k_rot_[j];
    f_static.noalias() += fr.c[j] * f_static_[j];
  }
  for (int j = 0; j < 3; ++j) gmat.noalias() += fr.omega(j) * gyro_[j];
  {
    // The modal static load was built with the root at zero pitch; correct the centrifugal load
    // of the root offset for the actual pitch: ∫ρDᵀP(ω)(r_root(θ) − r_root(0)).
    const Vec3 dr = fr.root - root0_;
    if (dr.squaredNorm() > 0.0) {
      const Vec3 p_dr = fr.omega.squaredNorm() * dr - fr.omega * fr.omega.dot(dr);
      f_static.noalias() += uniform_force_ * p_dr;
    }
  }
  ModalVector g_s = gmat * ydot + k * y - f_static;
  if (options_.pitch_inertia) g_s.noalias() -= euler_force_ * fr.alpha;
  if (options_.nonlinear_structure) {
    // Elastic force beyond the linear model (ModalModel::NonlinearElasticForce).
    ModalVector f_el = ModalVector::Zero(n_);
    ModalMatrix k_lin = k_el_;
    ModalVector f_lin = ModalVector::Zero(n_);
    for (int j = 0; j < 6; ++j) {
      if (fr.c[j] == 0.0) continue;
      k_lin.noalias() += fr.c[j] * k_prestress_[j];
      f_lin.noalias() += fr.c[j] * f_prestress_[j];
    }
    const int ng = static_cast<int>(gauss_.size());
    for (int g = 0; g < ng; ++g) {
      const GaussData& gd = gauss_[g];
      double tension = 0.0;
      for (int j = 0; j < 6; ++j) tension += fr.c[j] * gd.tension_basis[j];
      const FieldVector field = gd.phi * y;
      const FieldVector grad = gd.energy.Gradient(field, tension / gd.ea);
      f_el.noalias() += gd.weight * (gd.phi.transpose() * grad);
      // Foreshortening Coriolis inputs (ModalModel::CoriolisForeshorteningForce).
      const FieldVector fd = gd.phi * ydot;
      ga_(g) = field(kFieldVx) * fd(kFieldVx) + field(kFieldWx) * fd(kFieldWx);
      gb_(g) = gd.m * (fr.omega.z() * fd(kFieldV) - fr.omega.y() * fd(kFieldW));
    }
    g_s.noalias() += f_el - f_lin - k_lin * y;
    gdot_.noalias() = tail_ * gb_;
    ga_.array() *= gw_.array();
    sdot_.noalias() = tail_.transpose() * ga_;
    for (int g = 0; g < ng; ++g) {
      const GaussData& gd = gauss_[g];
      const FieldVector field = gd.phi * y;
      const double c1 = 2.0 * gd.weight * gdot_(g);
      const double c2 = 2.0 * gd.m * sdot_(g);  // weight · m · (sdot / weight)
      g_s.noalias() += c1 * (field(kFieldVx) * gd.phi.row(kFieldVx).transpose() +
                             field(kFieldWx) * gd.phi.row(kFieldWx).transpose());
      g_s.noalias() -= c2 * (fr.omega.z() * gd.phi.row(kFieldV).transpose() -
                             fr.omega.y() * gd.phi.row(kFieldW).transpose());
    }
  }

  // Aerodynamics: strips with the known accelerations, apparent mass from the sensitivities.
  ModalVector q = ModalVector::Zero(n_);
  ModalMatrix m_tot = mass_;
  StallSwitch attached;
  const int ns = static_cast<int>(strips_.size());
  for (int i = 0; i < ns; ++i) {
    StripKinematics(fr, i, psi, y, ydot, flight);
    StripScratch& sc = scratch_[i];
    const StallSwitch& sw = switches != nullptr ? switches[i] : attached;
    const AeroStrip& st = strips_[i];
    double* xdot = dstate != nullptr ? dstate + st.state_offset : nullptr;
    aero_[i].Evaluate(sc.motion, sw, state + st.state_offset, st.num_states > 0 ? xdot : nullptr,
                      &sc.loads);
    q.noalias() += sc.force_map * Eigen::Vector3d(sc.loads.q_x, sc.loads.p_eta, sc.loads.p_zeta);
    if (options_.apparent_mass) {
      aero_[i].AccelerationSensitivity(sc.motion, sw, &sc.sens);
      Eigen::Matrix3d s;
      for (int c = 0; c < 3; ++c) {
        s(0, c) = sc.sens.loads[1][c];
        s(1, c) = sc.sens.loads[4][c];
        s(2, c) = sc.sens.loads[5][c];
      }
      const Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxModes> sa = s * sc.accel_map;
      m_tot.noalias() -= sc.force_map * sa;
    }
    if (st.flap >= 0 && (st.flap_mass_kg_m > 0.0 || st.flap_inertia_kg_m > 0.0)) {
      // Flap inertial loads F = −m_f a_cg at the c.g. and −I_f (ω̇_x + δ̈) about x, by virtual
      // work; their ÿ part is added mass.
      const ModeFields& phi = strip_data_[i].phi;
      const double dx = st.width_m;
      q.noalias() -= dx * st.flap_mass_kg_m * (sc.flap_map.transpose() * sc.flap_accel_known);
      q.noalias() -=
          dx * st.flap_inertia_kg_m * sc.flap_rot_accel_known * phi.row(kFieldPhi).transpose();
      m_tot.noalias() += dx * st.flap_mass_kg_m * (sc.flap_map.transpose() * sc.flap_map);
      m_tot.noalias() +=
          dx * st.flap_inertia_kg_m * (phi.row(kFieldPhi).transpose() * phi.row(kFieldPhi));
    }
  }
  ModalVector rhs = q - g_s;
  for (int j = 0; j < n_; ++j) {
    if (!frozen_[j]) continue;
    m_tot.row(j).setZero();
    m_tot(j, j) = 1.0;
    rhs(j) = 0.0;
  }
  const Eigen::PartialPivLU<ModalMatrix> lu(m_tot);
  const ModalVector yddot = lu.solve(rhs);
  if (yddot_out != nullptr) *yddot_out = yddot;
  if (dstate == nullptr) return;

  const double inv_omega = 1.0 / omega_;
  for (int j = 0; j < n_; ++j) {
    dstate[j] = state[n_ + j];
    dstate[n_ + j] = yddot(j) * inv_omega * inv_omega;
  }
  for (int i = 0; i < ns; ++i) {
    const AeroStrip& st = strips_[i];
    if (st.num_states == 0) continue;
    double* xdot = dstate + st.state_offset;
    if (options_.apparent_mass) {
      const StripScratch& sc = scratch_[i];
      const Eigen::Vector3d acc = sc.accel_map * yddot;
      for (int j = 0; j < st.num_states; ++j) {
        xdot[j] += sc.sens.states[j][0] * acc(0) + sc.sens.states[j][1] * acc(1) +
                   sc.sens.states[j][2] * acc(2);
      }
    }
    for (int j = 0; j < st.num_states; ++j) xdot[j] *= inv_omega;
  }
}

void BladeAeroelasticModel::Derivative(double psi, const double* state,
                                       const BladeControls& controls, const FlightInputs& flight,
                                       const StallSwitch* switches, double* dstate) const {
  Frame fr;
  Core(psi, state, controls, flight, switches, dstate, nullptr, &fr);
}

void BladeAeroelasticModel::Evaluate(double psi, const double* state, const BladeControls& controls,
                                     const FlightInputs& flight, const StallSwitch* switches,
                                     double* dstate, BladeSnapshot* snapshot) const {
  Frame fr;
  ModalVector yddot;
  Core(psi, state, controls, flight, switches, dstate, &yddot, &fr);
  if (snapshot == nullptr) return;
  const Eigen::Map<const Eigen::VectorXd> y_map(state, n_);
  const Eigen::Map<const Eigen::VectorXd> yp_map(state + n_, n_);
  const ModalVector y = y_map;
  const ModalVector ydot = omega_ * yp_map;
  snapshot->y_psi2 = yddot / (omega_ * omega_);
  RootLoads(fr, y, ydot, yddot, snapshot);
  const FieldVector tip = tip_phi_ * y;
  snapshot->tip_deflection = Vec3(tip(kFieldU), tip(kFieldV), tip(kFieldW));
  snapshot->tip_twist_rad = tip(kFieldPhi);
  if (snapshot->strips.size() != strips_.size()) snapshot->strips.resize(strips_.size());
  FlapSamples(yddot, snapshot);
  for (std::size_t i = 0; i < strips_.size(); ++i) {
    const StripScratch& sc = scratch_[i];
    StripSample& o = snapshot->strips[i];
    o.alpha_eff_deg = sc.loads.alpha_eff_deg;
    o.inflow_ratio = sc.inflow_ratio;
    o.u_t = sc.motion.u_t;
    o.u_p = sc.motion.u_p;
    o.mach = sc.loads.mach;
    o.cl = sc.loads.cl;
    o.lift_n_m = sc.loads.lift;
    o.circulation = sc.loads.circulation;
    o.reverse_flow = sc.motion.in_reverse_flow;
    const StripAerodynamics& sa = aero_[i];
    if (sa.options().reverse_flow && o.reverse_flow) {
      o.separated = false;  // reverse flow forces the attached phase (UpdateStall)
    } else if (sa.HasStall()) {
      o.separated = switches != nullptr && switches[i].phase != StallPhase::kAttached;
    } else {
      const double a_cr = OneraCriticalAngleDeg(o.mach, sa.options().onera);
      o.separated = o.alpha_eff_deg >= a_cr ||
                    (sa.options().onera.negative_stall && o.alpha_eff_deg <= -a_cr);
    }
  }
}

void BladeAeroelasticModel::AcousticSamples(double psi, const double* state,
                                            const BladeControls& controls,
                                            const FlightInputs& flight, const StallSwitch* switches,
                                            std::vector<StripAcousticSample>* out) const {
  Frame fr;
  ModalVector yddot;
  Core(psi, state, controls, flight, switches, nullptr, &yddot, &fr);
  out->resize(strips_.size());
  const Mat3 to_r = fr.tbr.transpose();  // B components → rotating hub frame components
  for (std::size_t i = 0; i < strips_.size(); ++i) {
    const StripScratch& sc = scratch_[i];
    Vec3 l(0.0, sc.loads.p_eta, sc.loads.p_zeta);
    if (options_.apparent_mass) {
      const Vec3 acc = sc.accel_map * yddot;
      for (int c = 0; c < 3; ++c) {
        l(1) += sc.sens.loads[4][c] * acc(c);
        l(2) += sc.sens.loads[5][c] * acc(c);
      }
    }
    // Rows of Tde are the deformed axes (x', η toward the leading edge, ζ up) in B, first order
    // in the slopes: orthonormalize (Gram–Schmidt) for the acoustic panels.
    const double* t = sc.tde;
    const Vec3 span = Vec3(t[0], t[1], t[2]).normalized();
    Vec3 chord = -Vec3(t[3], t[4], t[5]);
    chord = (chord - chord.dot(span) * span).normalized();
    const Vec3 normal = chord.cross(span);
    const double d = aero_[i].section().reference_axis_aft_of_quarter_chord;
    StripAcousticSample& o = (*out)[i];
    o.quarter_chord = to_r * (sc.position - d * chord);
    o.axes.col(0) = to_r * chord;
    o.axes.col(1) = to_r * normal;
    o.axes.col(2) = to_r * span;
    o.force_per_span = to_r * ApplyTransposed(t, l);
  }
}

// Per flap: the aerodynamic hinge moment (Eq. 4.55 plus its apparent-mass part) and the moment
// of the flap's d'Alembert loads about the hinge axis (the deformed x' axis through the hinge),
// balanced by the actuator: M_act = −(H_aero + H_inertia); power M_act·δ̇.
void BladeAeroelasticModel::FlapSamples(const ModalVector& yddot, BladeSnapshot* out) const {
  out->flaps.assign(options_.flaps.size(), FlapSample{});
  for (std::size_t i = 0; i < strips_.size(); ++i) {
    const AeroStrip& st = strips_[i];
    if (st.flap < 0) continue;
    const StripScratch& sc = scratch_[i];
    FlapSample& f = out->flaps[st.flap];
    f.deflection_rad = sc.motion.flap;
    f.rate_rad_s = sc.motion.flap_rate;
    double aero = sc.loads.hinge_moment;
    if (options_.apparent_mass) {
      const Vec3 acc = sc.accel_map * yddot;
      for (int c = 0; c < 3; ++c) aero += sc.sens.loads[3][c] * acc(c);
    }
    double inertia = 0.0;
    if (st.flap_mass_kg_m > 0.0 || st.flap_inertia_kg_m > 0.0) {
      Vec3 force;
      double moment_x = 0.0;
      FlapInertialLoad(static_cast<int>(i), yddot, &force, &moment_x);
      const Vec3 axis(sc.tde[0], sc.tde[1], sc.tde[2]);
      // The flap's d'Alembert loads (−m_f a_cg, −I_f α) are the inertial loads it passes on.
      inertia = axis.dot((sc.flap_rho - sc.flap_rho_hinge).cross(force)) + moment_x;
    }
    const double dx = st.width_m;
    f.aero_hinge_moment_nm += dx * aero;
    f.actuator_moment_nm -= dx * (aero + inertia);
  }
  for (FlapSample& f : out->flaps) f.actuator_power_w = f.actuator_moment_nm * f.rate_rad_s;
}

void BladeAeroelasticModel::RootLoads(const Frame& fr, const ModalVector& y,
                                      const ModalVector& ydot, const ModalVector& yddot,
                                      BladeSnapshot* out) const {
  Vec3 fa = Vec3::Zero(), ma = Vec3::Zero();
  const std::vector<double>& node_x = blade_.modal.node_x;
  const int nn = static_cast<int>(node_x.size());
  if (static_cast<int>(out->section_loads.size()) != nn) out->section_loads.resize(nn);
  // Elastic-axis points of the nodes (B, from the hub centre).
  Vec3 node_pos[64];
  const int nk = std::min(nn, 64);
  for (int k = 0; k < nk; ++k) {
    const FieldVector f = node_phi_[k] * y;
    node_pos[k] = fr.root + Vec3(node_x[k] + f(kFieldU), f(kFieldV), f(kFieldW));
    out->section_loads[k].force.setZero();
    out->section_loads[k].moment.setZero();
  }
  auto add_outboard = [&](double x, const Vec3& pos, const Vec3& force, const Vec3& moment) {
    for (int k = 0; k < nk && node_x[k] < x; ++k) {
      out->section_loads[k].force += force;
      out->section_loads[k].moment += (pos - node_pos[k]).cross(force) + moment;
    }
  };
  for (std::size_t i = 0; i < strips_.size(); ++i) {
    const StripScratch& sc = scratch_[i];
    Vec3 l(sc.loads.q_x, sc.loads.p_eta, sc.loads.p_zeta);
    if (options_.apparent_mass) {
      const Vec3 acc = sc.accel_map * yddot;
      for (int c = 0; c < 3; ++c) {
        l(0) += sc.sens.loads[1][c] * acc(c);
        l(1) += sc.sens.loads[4][c] * acc(c);
        l(2) += sc.sens.loads[5][c] * acc(c);
      }
    }
    const Vec3 force = ApplyTransposed(sc.tde, Vec3(0.0, l(1), l(2)));
    const Vec3 moment = ApplyTransposed(sc.tde, Vec3(l(0), 0.0, 0.0));
    const double dx = strips_[i].width_m;
    fa += dx * force;
    ma += dx * (sc.position.cross(force) + moment);
    add_outboard(strips_[i].x_m, sc.position, dx * force, dx * moment);
  }
  Vec3 fi = Vec3::Zero(), mi = Vec3::Zero();
  const Vec3 ex = Vec3::UnitX();
  const Vec3& w = fr.omega_full;
  for (const GaussData& gd : gauss_) {
    const FieldVector f = gd.phi * y;
    const FieldVector fd = gd.phi * ydot;
    const FieldVector fdd = gd.phi * yddot;
    const Vec3 r_rel(gd.x + f(kFieldU), f(kFieldV), f(kFieldW));
    const Vec3 d_dot(fd(kFieldU), fd(kFieldV), fd(kFieldW));
    const Vec3 d_ddot(fdd(kFieldU), fdd(kFieldV), fdd(kFieldW));
    const Vec3 pos = fr.root + r_rel;
    const Vec3 v = d_dot + omega_ * fr.k.cross(pos) + fr.theta_dot * ex.cross(r_rel);
    const Vec3 v_dot = d_ddot + omega_ * fr.k_dot.cross(pos) + omega_ * fr.k.cross(fr.root_dot) +
                       (omega_ * fr.k + fr.theta_dot * ex).cross(d_dot) +
                       fr.theta_ddot * ex.cross(r_rel);
    const Vec3 a = v_dot + w.cross(v);
    const Vec3 ws = w + fd(kFieldPhi) * ex;
    const Vec3 ws_dot = fr.alpha_full + fdd(kFieldPhi) * ex + fd(kFieldPhi) * w.cross(ex);
    const Vec3 rho(0.0, gd.my / gd.m, gd.mz / gd.m);
    const Vec3 a_cg = a + ws_dot.cross(rho) + ws.cross(ws.cross(rho));
    Mat3 j;
    j << gd.iyy + gd.izz, 0, 0, 0, gd.izz, -gd.iyz, 0, -gd.iyz, gd.iyy;
    const Vec3 force = -gd.m * a_cg;
    const Vec3 moment = -gd.m * rho.cross(a) - j * ws_dot - ws.cross(j * ws);
    fi += gd.weight * force;
    mi += gd.weight * (pos.cross(force) + moment);
    add_outboard(gd.x, pos, gd.weight * force, gd.weight * moment);
  }
  // The flaps' inertial loads, at their c.g.
  for (std::size_t i = 0; i < strips_.size(); ++i) {
    const AeroStrip& st = strips_[i];
    if (st.flap < 0 || (st.flap_mass_kg_m == 0.0 && st.flap_inertia_kg_m == 0.0)) continue;
    Vec3 force;
    double moment_x = 0.0;
    FlapInertialLoad(static_cast<int>(i), yddot, &force, &moment_x);
    const Vec3 pos = scratch_[i].position + scratch_[i].flap_rho;
    const Vec3 f = st.width_m * force;
    const Vec3 m = st.width_m * moment_x * ex;
    fi += f;
    mi += pos.cross(f) + m;
    add_outboard(st.x_m, pos, f, m);
  }
  out->root_aero.force = fr.tbr.transpose() * fa;
  out->root_aero.moment = fr.tbr.transpose() * ma;
  out->root.force = fr.tbr.transpose() * (fa + fi);
  out->root.moment = fr.tbr.transpose() * (ma + mi);
}

void BladeAeroelasticModel::UpdateStall(double psi, const double* state,
                                        const BladeControls& controls, const FlightInputs& flight,
                                        double dpsi, StallSwitch* switches) const {
  if (!options_.dynamic_stall) return;
  Frame fr;
  MakeFrame(psi, controls, &fr);
  const Eigen::Map<const Eigen::VectorXd> y_map(state, n_);
  const Eigen::Map<const Eigen::VectorXd> yp_map(state + n_, n_);
  const ModalVector y = y_map;
  const ModalVector ydot = omega_ * yp_map;
  for (std::size_t i = 0; i < strips_.size(); ++i) {
    if (!aero_[i].HasStall()) continue;
    StripKinematics(fr, static_cast<int>(i), psi, y, ydot, flight);
    aero_[i].UpdateStall(scratch_[i].motion, dpsi / omega_, &switches[i]);
  }
}

}  // namespace rotorstudy::rotor
