// Free vibration, mode identification and the reduced modal model; see modal_analysis.h.
#include "engine/rotor/structure/modal_analysis.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/core/option_check.h"

namespace rotorstudy::rotor {

std::string_view ToString(ModeType type) {
  switch (type) {
    case ModeType::kFlap:
      return "flap";
    case ModeType::kLag:
      return "lag";
    case ModeType::kTorsion:
      return "torsion";
    case ModeType::kAxial:
      return "axial";
  }
  return "unknown";
}

std::string Mode::Name() const {
  static constexpr char kLetter[] = {'f', 'l', 't', 'a'};
  return fmt::format("{}{}", kLetter[static_cast<int>(type)], order);
}

const Mode* FreeVibrationSummary::Find(ModeType type, int order) const {
  for (const Mode& m : modes) {
    if (m.type == type && m.order == order) return &m;
  }
  return nullptr;
}

namespace {

// Field block of each free DOF: 0 flap (w, w'), 1 lag (v, v'), 2 torsion (φ), 3 axial (u).
std::vector<int> DofBlocks(const BeamModel& model) {
  std::vector<int> block(model.num_free_dofs(), 0);
  for (int node = 1; node <= model.num_elements(); ++node) {
    block[model.FreeIndex(node, NodeDof::kV)] = 1;
    block[model.FreeIndex(node, NodeDof::kVx)] = 1;
    block[model.FreeIndex(node, NodeDof::kW)] = 0;
    block[model.FreeIndex(node, NodeDof::kWx)] = 0;
    block[model.FreeIndex(node, NodeDof::kPhi)] = 2;
    block[model.FreeIndex(node, NodeDof::kU)] = 3;
  }
  for (int e = 0; e < model.num_elements(); ++e) {
    block[model.MidIndex(e, false)] = 2;
    block[model.MidIndex(e, true)] = 3;
  }
  return block;
}

// DOFs carrying the nodal values of the field of a type (for normalisation).
std::vector<int> ValueDofs(const BeamModel& model, ModeType type) {
  std::vector<int> dofs;
  for (int node = 1; node <= model.num_elements(); ++node) {
    switch (type) {
      case ModeType::kFlap:
        dofs.push_back(model.FreeIndex(node, NodeDof::kW));
        break;
      case ModeType::kLag:
        dofs.push_back(model.FreeIndex(node, NodeDof::kV));
        break;
      case ModeType::kTorsion:
        dofs.push_back(model.FreeIndex(node, NodeDof::kPhi));
        break;
      case ModeType::kAxial:
        dofs.push_back(model.FreeIndex(node, NodeDof::kU));
        break;
    }
  }
  return dofs;  // the last entry is the tip
}

}  // namespace

FreeVibrationSummary SolveFreeVibration(const BeamModel& model, const Eigen::Vector3d& omega_b) {
  FreeVibrationSummary out;
  out.rotor_speed_rad_s = omega_b.norm();
  const Eigen::MatrixXd k = model.Stiffness(omega_b);
  const Eigen::MatrixXd& m = model.mass();
  if (!k.allFinite() || !m.allFinite()) {
    out.message = "the stiffness or mass matrix is not finite";
    return out;
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(
      k, m, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (solver.info() != Eigen::Success) {
    out.message = "the generalized eigensolver failed (mass matrix not positive definite?)";
    return out;
  }
  const Eigen::VectorXd& lambda = solver.eigenvalues();
  if (!lambda.allFinite() || lambda(0) <= 0.0) {
    out.message = fmt::format("non-positive eigenvalue {} (the blade is statically unstable)",
                              lambda.size() > 0 ? lambda(0) : 0.0);
    return out;
  }
  const std::vector<int> block = DofBlocks(model);
  std::array<int, 4> count{};
  for (int i = 0; i < lambda.size(); ++i) {
    Mode mode;
    Eigen::VectorXd q = solver.eigenvectors().col(i);
    std::array<double, 4> energy{};
    const Eigen::VectorXd mq = m * q;
    // Block-diagonal kinetic energy: Σ_{i,j in block} q_i M_ij q_j.
    for (int a = 0; a < q.size(); ++a) {
      for (int b = 0; b < q.size(); ++b) {
        if (block[a] == block[b]) energy[block[a]] += q(a) * m(a, b) * q(b);
      }
    }
    (void)mq;
    double total = energy[0] + energy[1] + energy[2] + energy[3];
    int best = 0;
    for (int t = 0; t < 4; ++t) {
      energy[t] /= total;
      if (energy[t] > energy[best]) best = t;
    }
    mode.type = static_cast<ModeType>(best);
    mode.order = ++count[best];
    mode.energy_fractions = energy;
    mode.frequency_rad_s = std::sqrt(lambda(i));
    mode.frequency_hz = mode.frequency_rad_s / (2.0 * std::numbers::pi);
    mode.per_rev = out.rotor_speed_rad_s > 0.0 ? mode.frequency_rad_s / out.rotor_speed_rad_s
                                               : std::numeric_limits<double>::quiet_NaN();
    const std::vector<int> values = ValueDofs(model, mode.type);
    double peak = 0.0;
    for (int d : values) peak = std::max(peak, std::abs(q(d)));
    double sign = q(values.back()) >= 0.0 ? 1.0 : -1.0;
    if (std::abs(q(values.back())) < 1e-6 * peak) {
      for (int d : values) {
        if (std::abs(q(d)) == peak) sign = q(d) >= 0.0 ? 1.0 : -1.0;
      }
    }
    mode.shape = q * (sign / peak);
    out.modes.push_back(std::move(mode));
  }
  out.ok = true;
  out.message.clear();
  return out;
}

bool ModalSelection::IsValid(std::string* why) const {
  if (flap < 0 || lag < 0 || torsion < 0 || axial < 0 || flap + lag + torsion + axial == 0) {
    return OptionCheck("ModalSelection", why)
        .FailText("flap/lag/torsion/axial", fmt::format("{}/{}/{}/{}", flap, lag, torsion, axial),
                  "counts must be >= 0 and not all zero");
  }
  return true;
}

ModalModelSummary BuildModalModel(const BeamModel& fe, const FreeVibrationSummary& vibration,
                                  const ModalSelection& selection) {
  ModalModelSummary out;
  std::string why;
  if (!vibration.ok) {
    out.message = "free vibration failed: " + vibration.message;
    return out;
  }
  if (!selection.IsValid(&why)) {
    out.message = why;
    return out;
  }
  ModalModel& mm = out.model;
  const std::array<std::pair<ModeType, int>, 4> wanted = {
      std::pair{ModeType::kFlap, selection.flap}, std::pair{ModeType::kLag, selection.lag},
      std::pair{ModeType::kTorsion, selection.torsion},
      std::pair{ModeType::kAxial, selection.axial}};
  for (const auto& [type, n] : wanted) {
    for (int k = 1; k <= n; ++k) {
      const Mode* mode = vibration.Find(type, k);
      if (mode == nullptr) {
        out.message = fmt::format("no {} mode {} among the {} modes of the FE model",
                                  ToString(type), k, vibration.modes.size());
        return out;
      }
      mm.modes.push_back(*mode);
    }
  }
  const int nm = mm.num_modes();
  mm.shapes.resize(fe.num_free_dofs(), nm);
  for (int j = 0; j < nm; ++j) mm.shapes.col(j) = mm.modes[j].shape;
  const Eigen::MatrixXd& phi = mm.shapes;
  mm.omega_b = fe.blade().OmegaB();
  mm.mass = phi.transpose() * fe.mass() * phi;
  mm.elastic_stiffness = phi.transpose() * fe.elastic_stiffness() * phi;
  for (int k = 0; k < 6; ++k) {
    const Eigen::Matrix3d p = CentrifugalBasis(k);
    mm.rotational_stiffness[k] = phi.transpose() * fe.RotationalStiffness(p) * phi;
    mm.static_load_basis[k] = phi.transpose() * (fe.CentrifugalForce(p) - fe.PrestressForce(p));
  }
  for (int i = 0; i < 3; ++i) {
    mm.gyroscopic_basis[i] = phi.transpose() * fe.Gyroscopic(Eigen::Vector3d::Unit(i)) * phi;
  }
  std::array<std::vector<double>, 6> tension;
  for (int k = 0; k < 6; ++k) {
    tension[k] = fe.AxialForce(CentrifugalBasis(k));
    mm.prestress_stiffness_basis[k] = Eigen::MatrixXd::Zero(nm, nm);
    mm.prestress_force_basis[k] = Eigen::VectorXd::Zero(nm);
  }
  const FieldVector zero = FieldVector::Zero();
  const auto& gps = fe.gauss_points();
  for (std::size_t i = 0; i < gps.size(); ++i) {
    ModalModel::GaussPoint g;
    g.x_m = gps[i].x_m;
    g.weight_m = gps[i].weight_m;
    g.strain_energy = gps[i].strain_energy;
    g.ea_n = gps[i].section.ea_n;
    g.mass_kg_m = gps[i].section.mass_kg_m;
    for (int k = 0; k < 6; ++k) g.tension_basis[k] = tension[k][i];
    g.phi.resize(kFieldSize, nm);
    for (int j = 0; j < nm; ++j) {
      g.phi.col(j) = gps[i].interpolation * fe.Gather(gps[i].element, phi.col(j));
    }
    const FieldMatrix h0 = g.strain_energy.Hessian(zero, 0.0);
    for (int k = 0; k < 6; ++k) {
      const double prestrain = tension[k][i] / g.ea_n;
      mm.prestress_stiffness_basis[k] +=
          g.weight_m * g.phi.transpose() * (g.strain_energy.Hessian(zero, prestrain) - h0) * g.phi;
      mm.prestress_force_basis[k] +=
          g.weight_m * g.phi.transpose() * g.strain_energy.Gradient(zero, prestrain);
    }
    mm.gauss_points.push_back(std::move(g));
  }
  mm.tail_integral = fe.TailIntegral();
  mm.node_x = fe.node_x();
  mm.length_m = fe.blade().length_m;
  out.ok = true;
  out.message.clear();
  return out;
}

Eigen::MatrixXd ModalModel::Stiffness(const Eigen::Vector3d& omega) const {
  Eigen::MatrixXd k = elastic_stiffness;
  for (int i = 0; i < 6; ++i) k += CentrifugalCoefficient(omega, i) * rotational_stiffness[i];
  return k;
}

Eigen::MatrixXd ModalModel::Gyroscopic(const Eigen::Vector3d& omega) const {
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(num_modes(), num_modes());
  for (int i = 0; i < 3; ++i) g += omega(i) * gyroscopic_basis[i];
  return g;
}

Eigen::VectorXd ModalModel::StaticLoad(const Eigen::Vector3d& omega) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(num_modes());
  for (int i = 0; i < 6; ++i) f += CentrifugalCoefficient(omega, i) * static_load_basis[i];
  return f;
}

Eigen::Matrix<double, kFieldSize, Eigen::Dynamic> ModalModel::FieldShapes(double s) const {
  // Re-interpolate from the nodal values: the element DOFs of each mode are gathered from the
  // free-DOF shapes with the same numbering as BeamModel (root clamped).
  const double x = std::clamp(s, 0.0, 1.0) * length_m;
  const int ne = static_cast<int>(node_x.size()) - 1;
  int e = 0;
  while (e + 1 < ne && x > node_x[e + 1]) ++e;
  const double le = node_x[e + 1] - node_x[e];
  const FieldInterpolation n = ElementInterpolation((x - node_x[e]) / le, le);
  auto free = [](int node, int dof) { return node <= 0 ? -1 : 8 * node + dof - 6; };
  const int a = e, b = e + 1;
  const std::array<int, kElementDofs> dofs = {
      free(a, 0), free(a, 1), free(b, 0), free(b, 1), free(a, 2), free(a, 3), free(b, 2),
      free(b, 3), free(a, 4), 8 * e,      free(b, 4), free(a, 5), 8 * e + 1,  free(b, 5)};
  Eigen::Matrix<double, kFieldSize, Eigen::Dynamic> out(kFieldSize, num_modes());
  for (int j = 0; j < num_modes(); ++j) {
    ElementVector qe;
    for (int i = 0; i < kElementDofs; ++i) qe(i) = dofs[i] >= 0 ? shapes(dofs[i], j) : 0.0;
    out.col(j) = n * qe;
  }
  return out;
}

Eigen::VectorXd ModalModel::ElasticForce(const Eigen::VectorXd& y,
                                         const Eigen::Vector3d& omega) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(num_modes());
  for (const GaussPoint& g : gauss_points) {
    double tension = 0.0;
    for (int k = 0; k < 6; ++k) tension += CentrifugalCoefficient(omega, k) * g.tension_basis[k];
    const FieldVector field = g.phi * y;
    f.noalias() +=
        g.weight_m * (g.phi.transpose() * g.strain_energy.Gradient(field, tension / g.ea_n));
  }
  return f;
}

Eigen::VectorXd ModalModel::CoriolisForeshorteningForce(const Eigen::VectorXd& y,
                                                        const Eigen::VectorXd& ydot,
                                                        const Eigen::Vector3d& omega) const {
  const int n = static_cast<int>(gauss_points.size());
  Eigen::VectorXd a(n), b(n), w(n);
  std::vector<FieldVector> f(n);
  for (int g = 0; g < n; ++g) {
    const GaussPoint& gp = gauss_points[g];
    f[g] = gp.phi * y;
    const FieldVector fd = gp.phi * ydot;
    a(g) = f[g](kFieldVx) * fd(kFieldVx) + f[g](kFieldWx) * fd(kFieldWx);
    b(g) = gp.mass_kg_m * (omega.z() * fd(kFieldV) - omega.y() * fd(kFieldW));
    w(g) = gp.weight_m;
  }
  // Ġ = tail · b; ṡ_f = W⁻¹ tailᵀ W a (the adjoint, so that Σ w a Ġ = Σ w b ṡ_f exactly).
  const Eigen::VectorXd gdot = tail_integral * b;
  const Eigen::VectorXd sdot = (tail_integral.transpose() * w.cwiseProduct(a)).cwiseQuotient(w);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(num_modes());
  for (int g = 0; g < n; ++g) {
    const GaussPoint& gp = gauss_points[g];
    const double c1 = 2.0 * gp.weight_m * gdot(g);
    const double c2 = 2.0 * gp.weight_m * gp.mass_kg_m * sdot(g);
    out.noalias() +=
        c1 *
        (f[g](kFieldVx) * gp.phi.row(kFieldVx) + f[g](kFieldWx) * gp.phi.row(kFieldWx)).transpose();
    out.noalias() -=
        c2 * (omega.z() * gp.phi.row(kFieldV) - omega.y() * gp.phi.row(kFieldW)).transpose();
  }
  return out;
}

Eigen::VectorXd ModalModel::NonlinearElasticForce(const Eigen::VectorXd& y,
                                                  const Eigen::Vector3d& omega) const {
  Eigen::VectorXd f = ElasticForce(y, omega) - elastic_stiffness * y;
  for (int k = 0; k < 6; ++k) {
    const double c = CentrifugalCoefficient(omega, k);
    if (c == 0.0) continue;
    f.noalias() -= c * (prestress_force_basis[k] + prestress_stiffness_basis[k] * y);
  }
  return f;
}

}  // namespace rotorstudy::rotor
