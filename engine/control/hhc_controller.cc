// Higher-harmonic control; see hhc_controller.h.
#include "engine/control/hhc_controller.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/control/flap_input.h"
#include "engine/core/errors.h"
#include "engine/core/option_check.h"

namespace rotorstudy::control {
namespace {

void Refuse(const std::string& field, double value, const std::string& rule) {
  throw UsageError(OptionMessage("HhcSettings." + field, fmt::format("{}", value), rule));
}

}  // namespace

void CheckHhcSettings(const HhcSettings& s) {
  if (!(s.relaxation > 0.0 && s.relaxation <= 1.0)) {
    Refuse("relaxation", s.relaxation, "not in " + IntervalText("0", "1", true, false));
  }
  if (s.updates < 0 || s.updates > 1000) {
    Refuse("updates", s.updates, "not in " + IntervalText("0", "1000", false, false));
  }
  if (!(s.flap_limit_deg > 0.0 && s.flap_limit_deg <= 30.0)) {
    Refuse("flap_limit_deg", s.flap_limit_deg,
           "not in " + IntervalText("0", "30", true, false, "deg"));
  }
  if (!(s.limit_band > 0.0 && s.limit_band < 1.0)) {
    Refuse("limit_band", s.limit_band, "not in " + IntervalText("0", "1", true, true));
  }
  if (!(s.weight >= 0.0 && std::isfinite(s.weight))) Refuse("weight", s.weight, "must be >= 0");
  if (!(s.identification_step_deg > 0.0 && s.identification_step_deg <= 5.0)) {
    Refuse("identification_step_deg", s.identification_step_deg,
           "not in " + IntervalText("0", "5", true, false, "deg"));
  }
  if (s.wake_probes < 0 || s.wake_probes > 10) {
    Refuse("wake_probes", s.wake_probes, "not in " + IntervalText("0", "10", false, false));
  }
}

Eigen::VectorXd OptimalInput(const Eigen::MatrixXd& transfer, const Eigen::MatrixXd& q, double c_wu,
                             const Eigen::VectorXd& z, const Eigen::VectorXd& u,
                             const Eigen::VectorXd& curvature) {
  const Eigen::MatrixXd tq = transfer.transpose() * q;
  Eigen::MatrixXd a = tq * transfer;
  a.diagonal().array() += c_wu;
  if (curvature.size() == 0) {
    const Eigen::VectorXd z0 = z - transfer * u;  // the model's response to no input
    return -a.ldlt().solve(tq * z0);
  }
  a.diagonal() += curvature;
  return u - a.ldlt().solve(tq * z + c_wu * u);
}

double TuneWeight(const Eigen::MatrixXd& transfer, const Eigen::MatrixXd& q,
                  const Eigen::VectorXd& z, const Eigen::VectorXd& u, double flap_limit_deg,
                  double band, const Eigen::VectorXd& curvature) {
  auto peak = [&](double c) {
    return PeakDeflectionDeg(OptimalInput(transfer, q, c, z, u, curvature));
  };
  // Bracket on the scale of TᵀQT (+ K): from 1e-12 to 1e12 of its mean diagonal. The lower end
  // keeps the model's problem well posed when there are more inputs than independent outputs.
  Eigen::MatrixXd a = transfer.transpose() * q * transfer;
  if (curvature.size() > 0) a.diagonal() += curvature;
  const double scale = std::max(a.trace() / static_cast<double>(a.rows()), 1e-300);
  const double floor = scale * 1e-12;
  if (peak(floor) <= flap_limit_deg * (1.0 + band)) return floor;
  double lo = std::log(floor), hi = std::log(scale * 1e12);
  double c = std::exp(hi);
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    c = std::exp(mid);
    const double p = peak(c);
    if (std::abs(p - flap_limit_deg) <= band * flap_limit_deg) return c;
    if (p > flap_limit_deg) {
      lo = mid;  // still too large an input: weigh it more
    } else {
      hi = mid;
    }
  }
  return c;
}

Eigen::MatrixXd BroydenUpdate(const Eigen::MatrixXd& transfer, const Eigen::VectorXd& du,
                              const Eigen::VectorXd& dz) {
  return transfer + (dz - transfer * du) * du.transpose() / du.squaredNorm();
}

double ControlCost(const Eigen::MatrixXd& q, double c_wu, const Eigen::VectorXd& z,
                   const Eigen::VectorXd& u) {
  return z.dot(q * z) + c_wu * u.squaredNorm();
}

Eigen::MatrixXd CombinedWeights(const Eigen::MatrixXd& q1, const Eigen::MatrixXd& q2,
                                double w_alpha) {
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(q1.rows() + q2.rows(), q1.cols() + q2.cols());
  q.topLeftCorner(q1.rows(), q1.cols()) = w_alpha * q1;
  q.bottomRightCorner(q2.rows(), q2.cols()) = (1.0 - w_alpha) * q2;
  return q;
}

HhcResult RunHhc(const Plant& plant, const Eigen::VectorXd& u0, const Eigen::MatrixXd& q,
                 const HhcSettings& settings, const std::optional<Eigen::MatrixXd>& transfer,
                 const Plant* identification, const UpdateObserver& observer) {
  CheckHhcSettings(settings);
  if (u0.size() == 0 || u0.size() % kInputsPerFlap != 0) {
    throw InputError(fmt::format("the flap input has {} entries, not a multiple of {}", u0.size(),
                                 kInputsPerFlap));
  }
  HhcResult result;
  // A failed call leaves its reason in `failure`; ended() makes it the run's.
  std::string failure;
  auto call = [&](const Eigen::VectorXd& u, const std::string& what,
                  const Plant& p = {}) -> std::optional<Eigen::VectorXd> {
    ++result.plant_calls;
    PlantResponse r = p ? p(u) : plant(u);
    if (!r.ok || r.z.size() != q.rows() || !r.z.allFinite()) {
      failure = fmt::format(
          "{}: {}", what,
          r.ok ? fmt::format("response of {} entries for a {}×{} Q", r.z.size(), q.rows(), q.cols())
               : r.reason);
      return std::nullopt;
    }
    return r.z;
  };
  auto ended = [&]() {
    result.ok = false;
    result.reason = failure;
    return result;
  };
  const std::optional<Eigen::VectorXd> z_start = call(u0, "the uncontrolled response");
  if (!z_start) return ended();
  const double c_start = settings.tune_weight ? 0.0 : settings.weight;
  result.history.push_back({0,
                            u0,
                            *z_start,
                            {},
                            ControlCost(q, c_start, *z_start, u0),
                            c_start,
                            PeakDeflectionDeg(u0),
                            true,
                            0.0});
  if (observer) observer(result.history.back());
  Eigen::MatrixXd t;
  const std::vector<int>& curved = settings.curvature_outputs;
  for (int j : curved) {
    if (j < 0 || j >= q.rows()) {
      throw InputError(fmt::format("curvature output {} outside z's {} entries", j, q.rows()));
    }
  }
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(curved.size()), u0.size());
  if (transfer) {
    t = *transfer;
  } else {
    // One re-solve per input, each perturbed by the identification step (PHYSICS.md §2.16); with
    // curvature outputs two, ±step (central differences).
    const double s = settings.identification_step_deg;
    const Plant& fd = identification != nullptr ? *identification : plant;
    t.resize(q.rows(), u0.size());
    for (Eigen::Index i = 0; i < u0.size(); ++i) {
      Eigen::VectorXd u = u0;
      u[i] += s;
      const auto z = call(u, fmt::format("identifying input {}", i), fd);
      if (!z) return ended();
      if (curved.empty()) {
        t.col(i) = (*z - *z_start) / s;
        continue;
      }
      u[i] = u0[i] - s;
      const auto z_minus = call(u, fmt::format("identifying input {} (−step)", i), fd);
      if (!z_minus) return ended();
      t.col(i) = (*z - *z_minus) / (2.0 * s);
      for (std::size_t j = 0; j < curved.size(); ++j) {
        const int k = curved[j];
        h(static_cast<Eigen::Index>(j), i) =
            ((*z)[k] - 2.0 * (*z_start)[k] + (*z_minus)[k]) / (s * s);
      }
    }
  }
  result.curvature = h;
  // K = Σ_j Q_jj z_j H_j, each entry at least 0 (a model that would reward deflection by a
  // negative curvature is no model to trust): OptimalInput's second-order term.
  auto curvature_term = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
    if (curved.empty()) return {};
    Eigen::VectorXd k = Eigen::VectorXd::Zero(u0.size());
    for (std::size_t j = 0; j < curved.size(); ++j) {
      const int e = curved[j];
      k += q(e, e) * z[e] * h.row(static_cast<Eigen::Index>(j)).transpose();
    }
    return k.cwiseMax(0.0);
  };
  result.initial_transfer = t;
  // The relaxed step of the model's optimum from (u, z) (Eqs. 7.69–7.71) and its prediction.
  struct Plan {
    double c_wu;
    Eigen::VectorXd next, du, predicted;
  };
  auto plan = [&](const Eigen::VectorXd& u, const Eigen::VectorXd& z, double step) {
    const Eigen::VectorXd curvature = curvature_term(z);
    const double c = settings.tune_weight ? TuneWeight(t, q, z, u, settings.flap_limit_deg,
                                                       settings.limit_band, curvature)
                                          : settings.weight;
    const Eigen::VectorXd target = OptimalInput(t, q, c, z, u, curvature);
    Plan p{c, u + step * (target - u), {}, {}};
    p.du = p.next - u;
    p.predicted = z + t * p.du;
    for (std::size_t j = 0; j < curved.size(); ++j) {
      const auto row = h.row(static_cast<Eigen::Index>(j)).transpose();
      p.predicted[curved[j]] += 0.5 * p.du.dot(row.cwiseProduct(p.du));
    }
    return p;
  };
  // A curved entry's Broyden row is its slope at the step's middle: carry it to where the
  // controller stands, the step's end (`moved`) or its start.
  auto secant = [&](const Eigen::VectorXd& du, const Eigen::VectorXd& dz, bool moved) {
    t = BroydenUpdate(t, du, dz);
    for (std::size_t j = 0; j < curved.size(); ++j) {
      const auto row = h.row(static_cast<Eigen::Index>(j));
      t.row(curved[j]) += (moved ? 0.5 : -0.5) * row.cwiseProduct(du.transpose());
    }
  };
  if (identification != nullptr && !transfer) {
    for (int p = 0; p < settings.wake_probes; ++p) {
      const Plan probe = plan(u0, *z_start, settings.relaxation);
      if (probe.du.norm() <= settings.broyden_min_step_deg) break;
      const auto z = call(probe.next, fmt::format("wake probe {}", p + 1));
      if (!z) return ended();
      // The factor κ minimizing ‖dz − κ T du‖_Q over the linear part of the change, then the
      // secant: T exact along du, κ T across it. Bounded, so that a probe lost in the
      // fixed point's scatter cannot flip or blow up T.
      const Eigen::VectorXd linear = probe.predicted - *z_start;  // T du (+ curvature)
      const Eigen::VectorXd dz = *z - *z_start;
      const double den = linear.dot(q * linear);
      const double scale = den > 0.0 ? std::clamp(linear.dot(q * dz) / den, 0.1, 2.0) : 1.0;
      t *= scale;
      secant(probe.du, dz, false);
      result.probes.push_back({probe.next, *z, probe.predicted, scale});
    }
    if (!result.probes.empty()) result.probed_transfer = t;
  }
  result.identification_calls = result.plant_calls - 1;
  Eigen::VectorXd u = u0, z = *z_start;
  double step = settings.relaxation;
  for (int k = 1; k <= settings.updates; ++k) {
    const Plan p = plan(u, z, step);
    const double c = p.c_wu;
    const Eigen::VectorXd& next = p.next;
    const Eigen::VectorXd& du = p.du;
    const Eigen::VectorXd& predicted = p.predicted;
    const auto z_next = call(next, fmt::format("update {}", k));
    if (!z_next && !settings.safeguard) return ended();
    if (!z_next) {
      // Rejected like an update that raised J: stay, halve the step, go on.
      result.failed_updates.push_back({k, next, failure});
      step *= 0.5;
      continue;
    }
    const double cost = ControlCost(q, c, *z_next, next);
    const bool accepted = !settings.safeguard || cost <= ControlCost(q, c, z, u);
    if (settings.broyden && du.norm() > settings.broyden_min_step_deg) {
      secant(du, *z_next - z, accepted);
    }
    result.history.push_back(
        {k, next, *z_next, predicted, cost, c, PeakDeflectionDeg(next), accepted, step});
    if (observer) observer(result.history.back());
    if (accepted) {
      u = next;
      z = *z_next;
      result.final_index = result.history.size() - 1;
      step = std::min(settings.relaxation, 2.0 * step);
    } else {
      step *= 0.5;
    }
  }
  result.transfer = t;
  return result;
}

}  // namespace rotorstudy::control
