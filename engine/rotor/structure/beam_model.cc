// Mesh, DOF map and assembly of the blade FE model; see beam_model.h.
#include "engine/rotor/structure/beam_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"

namespace rotorstudy::rotor {

bool BeamModelOptions::IsValid(std::string* why) const {
  const OptionCheck check("BeamModelOptions", why);
  if (node_fractions.empty() && !(num_elements >= 1 && num_elements <= 200)) {
    return check.Fail("num_elements", num_elements, "must be in [1, 200]");
  }
  if (!node_fractions.empty()) {
    if (node_fractions.size() < 2 || node_fractions.front() != 0.0 ||
        node_fractions.back() != 1.0) {
      return check.FailText("node_fractions",
                            fmt::format("{} node(s) from {} to {}", node_fractions.size(),
                                        node_fractions.front(), node_fractions.back()),
                            "must start at 0, end at 1 and hold at least two nodes");
    }
    for (std::size_t i = 1; i < node_fractions.size(); ++i) {
      if (!(node_fractions[i] > node_fractions[i - 1])) {
        return check.Fail(
            fmt::format("node_fractions[{}]", i), node_fractions[i],
            fmt::format("must exceed node_fractions[{}] = {}", i - 1, node_fractions[i - 1]));
      }
    }
  }
  if (gauss_points < 1 || gauss_points > 5) {
    return check.Fail("gauss_points", gauss_points, "must be in [1, 5]");
  }
  return true;
}

std::vector<double> DefaultNodeFractions(int num_elements, const std::vector<double>& breakpoints) {
  std::vector<double> nodes = {0.0, 1.0};
  for (double b : breakpoints) {
    if (b > 1e-9 && b < 1.0 - 1e-9) nodes.push_back(b);
  }
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end(),
                          [](double a, double b) { return std::abs(a - b) < 1e-9; }),
              nodes.end());
  while (static_cast<int>(nodes.size()) - 1 < num_elements) {
    std::size_t longest = 0;
    double best = -1.0;
    for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
      const double len = nodes[i + 1] - nodes[i];
      if (len >= best - 1e-12) {  // ties go to the outboard interval
        best = len;
        longest = i;
      }
    }
    nodes.insert(nodes.begin() + static_cast<long>(longest) + 1,
                 0.5 * (nodes[longest] + nodes[longest + 1]));
  }
  return nodes;
}

BeamModel::BeamModel(const BladeDefinition& blade, const BeamModelOptions& options)
    : blade_(blade), options_(options) {
  std::string why;
  if (!blade.IsValid(&why)) throw InputError(why);
  if (!options.IsValid(&why)) throw InputError(why);
  const std::vector<double> fractions =
      options.node_fractions.empty() ? DefaultNodeFractions(options.num_elements, blade.breakpoints)
                                     : options.node_fractions;
  for (double s : fractions) node_x_.push_back(s * blade.length_m);

  const GaussRule rule = GaussLegendreUnit(options.gauss_points);
  gauss_per_element_ = options.gauss_points;
  const int ng = gauss_per_element_;
  const double length = blade.length_m;
  for (int e = 0; e < num_elements(); ++e) {
    const double xa = node_x_[e], le = node_x_[e + 1] - node_x_[e];
    for (int g = 0; g < ng; ++g) {
      GaussPoint gp;
      gp.element = e;
      gp.xi = rule.xi[g];
      gp.x_m = xa + gp.xi * le;
      gp.weight_m = rule.weight[g] * le;
      const double s = gp.x_m / length;
      gp.twist_rad = blade.twist.Value(s);
      gp.twist_rate_rad_m = blade.twist.Slope(s) / length;
      gp.section = blade.section(s);
      if (!(gp.section.ea_n > 0.0) || !(gp.section.mass_kg_m > 0.0) || !(gp.section.gj_nm2 > 0.0)) {
        throw InputError(fmt::format(
            "blade section at x/L = {:.4f}: EA = {}, GJ = {} and mass = {} must all be > 0", s,
            gp.section.ea_n, gp.section.gj_nm2, gp.section.mass_kg_m));
      }
      gp.strain_energy = SectionStrainEnergy(gp.section, gp.twist_rad, gp.twist_rate_rad_m);
      gp.inertia = SectionInertia(gp.section, gp.twist_rad, options.rotary_inertia);
      gp.interpolation = ElementInterpolation(gp.xi, le);
      gauss_.push_back(gp);
    }
  }

  // Tail integrals of the Lagrange basis through the Gauss abscissae (for T₀ inside elements).
  tail_integral_ = Eigen::MatrixXd::Zero(ng, ng);
  const GaussRule fine = GaussLegendreUnit(5);
  for (int g = 0; g < ng; ++g) {
    const double from = rule.xi[g];
    for (int j = 0; j < ng; ++j) {
      double sum = 0.0;
      for (std::size_t k = 0; k < fine.xi.size(); ++k) {
        const double x = from + fine.xi[k] * (1.0 - from);
        double lj = 1.0;
        for (int m = 0; m < ng; ++m) {
          if (m != j) lj *= (x - rule.xi[m]) / (rule.xi[j] - rule.xi[m]);
        }
        sum += fine.weight[k] * (1.0 - from) * lj;
      }
      tail_integral_(g, j) = sum;
    }
  }

  const int n = num_free_dofs();
  mass_ = Eigen::MatrixXd::Zero(n, n);
  elastic_ = Eigen::MatrixXd::Zero(n, n);
  const FieldVector zero = FieldVector::Zero();
  for (int e = 0; e < num_elements(); ++e) {
    ElementMatrix me = ElementMatrix::Zero(), ke = ElementMatrix::Zero();
    for (int g = 0; g < ng; ++g) {
      const GaussPoint& gp = gauss_[e * ng + g];
      const FieldInterpolation& b = gp.interpolation;
      me += gp.weight_m * b.transpose() * gp.inertia.Mass() * b;
      ke += gp.weight_m * b.transpose() * gp.strain_energy.Hessian(zero, 0.0) * b;
    }
    Scatter(e, me, &mass_);
    Scatter(e, ke, &elastic_);
  }
}

int BeamModel::FreeIndex(int node, NodeDof dof) const {
  if (node <= 0) return -1;
  return 8 * node + static_cast<int>(dof) - 6;
}

int BeamModel::MidIndex(int element, bool axial) const { return 8 * element + (axial ? 1 : 0); }

std::array<int, kElementDofs> BeamModel::ElementDofs(int e) const {
  const int a = e, b = e + 1;
  return {FreeIndex(a, NodeDof::kV),  FreeIndex(a, NodeDof::kVx),  FreeIndex(b, NodeDof::kV),
          FreeIndex(b, NodeDof::kVx), FreeIndex(a, NodeDof::kW),   FreeIndex(a, NodeDof::kWx),
          FreeIndex(b, NodeDof::kW),  FreeIndex(b, NodeDof::kWx),  FreeIndex(a, NodeDof::kPhi),
          MidIndex(e, false),         FreeIndex(b, NodeDof::kPhi), FreeIndex(a, NodeDof::kU),
          MidIndex(e, true),          FreeIndex(b, NodeDof::kU)};
}

ElementVector BeamModel::Gather(int e, const Eigen::VectorXd& q) const {
  const auto dofs = ElementDofs(e);
  ElementVector qe;
  for (int i = 0; i < kElementDofs; ++i) qe(i) = dofs[i] >= 0 ? q(dofs[i]) : 0.0;
  return qe;
}

FieldVector BeamModel::FieldAt(double s, const Eigen::VectorXd& q) const {
  const double x = std::clamp(s, 0.0, 1.0) * blade_.length_m;
  int e = 0;
  while (e + 1 < num_elements() && x > node_x_[e + 1]) ++e;
  const double le = node_x_[e + 1] - node_x_[e];
  return ElementInterpolation((x - node_x_[e]) / le, le) * Gather(e, q);
}

void BeamModel::Scatter(int e, const ElementMatrix& ke, Eigen::MatrixXd* k) const {
  const auto dofs = ElementDofs(e);
  for (int i = 0; i < kElementDofs; ++i) {
    if (dofs[i] < 0) continue;
    for (int j = 0; j < kElementDofs; ++j) {
      if (dofs[j] >= 0) (*k)(dofs[i], dofs[j]) += ke(i, j);
    }
  }
}

std::vector<double> BeamModel::AxialForce(const Eigen::Matrix3d& p) const {
  const int ng = gauss_per_element_;
  const Eigen::Vector3d root = blade_.RootPositionB();
  std::vector<double> fx(gauss_.size());
  for (std::size_t i = 0; i < gauss_.size(); ++i) {
    const Eigen::Vector3d x_ea = root + Eigen::Vector3d(gauss_[i].x_m, 0, 0);
    fx[i] = gauss_[i].inertia.CentrifugalForce(p, x_ea)(kFieldU);
  }
  std::vector<double> t(gauss_.size(), 0.0);
  double outboard = 0.0;  // ∫ f_x over the elements beyond the current one
  for (int e = num_elements() - 1; e >= 0; --e) {
    const double le = node_x_[e + 1] - node_x_[e];
    double whole = 0.0;
    for (int g = 0; g < ng; ++g) whole += gauss_[e * ng + g].weight_m * fx[e * ng + g];
    for (int g = 0; g < ng; ++g) {
      double tail = 0.0;
      for (int j = 0; j < ng; ++j) tail += tail_integral_(g, j) * fx[e * ng + j];
      t[e * ng + g] = outboard + le * tail;
    }
    outboard += whole;
  }
  return t;
}

double BeamModel::RootAxialForce(const Eigen::Matrix3d& p) const {
  const Eigen::Vector3d root = blade_.RootPositionB();
  double sum = 0.0;
  for (const GaussPoint& gp : gauss_) {
    const Eigen::Vector3d x_ea = root + Eigen::Vector3d(gp.x_m, 0, 0);
    sum += gp.weight_m * gp.inertia.CentrifugalForce(p, x_ea)(kFieldU);
  }
  return sum;
}

Eigen::MatrixXd BeamModel::RotationalStiffness(const Eigen::Matrix3d& p) const {
  const int n = num_free_dofs();
  const int ng = gauss_per_element_;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n, n);
  const std::vector<double> tension = AxialForce(p);
  const Eigen::Vector3d root = blade_.RootPositionB();
  const FieldVector zero = FieldVector::Zero();
  for (int e = 0; e < num_elements(); ++e) {
    ElementMatrix ke = ElementMatrix::Zero();
    for (int g = 0; g < ng; ++g) {
      const int i = e * ng + g;
      const GaussPoint& gp = gauss_[i];
      const Eigen::Vector3d x_ea = root + Eigen::Vector3d(gp.x_m, 0, 0);
      const double prestrain = tension[i] / gp.section.ea_n;
      FieldMatrix kf =
          gp.strain_energy.Hessian(zero, prestrain) - gp.strain_energy.Hessian(zero, 0.0);
      kf(kFieldVx, kFieldVx) += tension[i];
      kf(kFieldWx, kFieldWx) += tension[i];
      kf -= gp.inertia.CentrifugalSoftening(p, x_ea);
      ke += gp.weight_m * gp.interpolation.transpose() * kf * gp.interpolation;
    }
    Scatter(e, ke, &k);
  }
  return k;
}

Eigen::MatrixXd BeamModel::Stiffness(const Eigen::Vector3d& omega) const {
  return elastic_ + RotationalStiffness(CentrifugalOperator(omega));
}

Eigen::MatrixXd BeamModel::Gyroscopic(const Eigen::Vector3d& omega) const {
  const int n = num_free_dofs();
  const int ng = gauss_per_element_;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n);
  for (int e = 0; e < num_elements(); ++e) {
    ElementMatrix ce = ElementMatrix::Zero();
    for (int g = 0; g < ng; ++g) {
      const GaussPoint& gp = gauss_[e * ng + g];
      ce += gp.weight_m * gp.interpolation.transpose() * gp.inertia.Gyroscopic(omega) *
            gp.interpolation;
    }
    Scatter(e, ce, &c);
  }
  return c;
}

Eigen::VectorXd BeamModel::CentrifugalForce(const Eigen::Matrix3d& p) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(num_free_dofs());
  const Eigen::Vector3d root = blade_.RootPositionB();
  for (const GaussPoint& gp : gauss_) {
    const Eigen::Vector3d x_ea = root + Eigen::Vector3d(gp.x_m, 0, 0);
    const FieldVector ff = gp.inertia.CentrifugalForce(p, x_ea);
    const ElementVector fe = gp.weight_m * gp.interpolation.transpose() * ff;
    const auto dofs = ElementDofs(gp.element);
    for (int i = 0; i < kElementDofs; ++i) {
      if (dofs[i] >= 0) f(dofs[i]) += fe(i);
    }
  }
  return f;
}

Eigen::VectorXd BeamModel::PrestressForce(const Eigen::Matrix3d& p) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(num_free_dofs());
  const std::vector<double> tension = AxialForce(p);
  const FieldVector zero = FieldVector::Zero();
  for (std::size_t i = 0; i < gauss_.size(); ++i) {
    const GaussPoint& gp = gauss_[i];
    const FieldVector g = gp.strain_energy.Gradient(zero, tension[i] / gp.section.ea_n);
    const ElementVector fe = gp.weight_m * gp.interpolation.transpose() * g;
    const auto dofs = ElementDofs(gp.element);
    for (int k = 0; k < kElementDofs; ++k) {
      if (dofs[k] >= 0) f(dofs[k]) += fe(k);
    }
  }
  return f;
}

Eigen::MatrixXd BeamModel::TailIntegral() const {
  const int ng = gauss_per_element_;
  const int n = static_cast<int>(gauss_.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int g = 0; g < n; ++g) {
    const int e = gauss_[g].element;
    const double le = node_x_[e + 1] - node_x_[e];
    for (int j = 0; j < ng; ++j) a(g, e * ng + j) = le * tail_integral_(g % ng, j);
    for (int h = (e + 1) * ng; h < n; ++h) a(g, h) = gauss_[h].weight_m;
  }
  return a;
}

double BeamModel::BladeMassKg() const {
  double m = 0.0;
  for (const GaussPoint& gp : gauss_) m += gp.weight_m * gp.section.mass_kg_m;
  return m;
}

double BeamModel::PolarMomentKgm2() const {
  const Eigen::Matrix3d p = CentrifugalOperator(blade_.ShaftAxisB());
  const Eigen::Vector3d root = blade_.RootPositionB();
  double sum = 0.0;
  for (const GaussPoint& gp : gauss_) {
    const Eigen::Vector3d x_ea = root + Eigen::Vector3d(gp.x_m, 0, 0);
    sum += gp.weight_m * gp.inertia.PolarMomentDensity(p, x_ea);
  }
  return sum;
}

double BeamModel::ElementStrainEnergy(int e, const ElementVector& q,
                                      const std::vector<double>& prestrain) const {
  double u = 0.0;
  for (int g = 0; g < gauss_per_element_; ++g) {
    const GaussPoint& gp = gauss_[e * gauss_per_element_ + g];
    u += gp.weight_m * gp.strain_energy.Energy(gp.interpolation * q, prestrain[g]);
  }
  return u;
}

ElementVector BeamModel::ElementInternalForce(int e, const ElementVector& q,
                                              const std::vector<double>& prestrain) const {
  ElementVector f = ElementVector::Zero();
  for (int g = 0; g < gauss_per_element_; ++g) {
    const GaussPoint& gp = gauss_[e * gauss_per_element_ + g];
    f += gp.weight_m * gp.interpolation.transpose() *
         gp.strain_energy.Gradient(gp.interpolation * q, prestrain[g]);
  }
  return f;
}

ElementMatrix BeamModel::ElementTangentStiffness(int e, const ElementVector& q,
                                                 const std::vector<double>& prestrain) const {
  ElementMatrix k = ElementMatrix::Zero();
  for (int g = 0; g < gauss_per_element_; ++g) {
    const GaussPoint& gp = gauss_[e * gauss_per_element_ + g];
    k += gp.weight_m * gp.interpolation.transpose() *
         gp.strain_energy.Hessian(gp.interpolation * q, prestrain[g]) * gp.interpolation;
  }
  return k;
}

}  // namespace rotorstudy::rotor
