// The rotor as the HHC plant; see rotor_plant.h.
#include "engine/control/rotor_plant.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/control/flap_input.h"
#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/rotor/acoustics/response_noise_input.h"

namespace rotorstudy::control {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace

const char* ToString(ControlQuantity q) {
  switch (q) {
    case ControlQuantity::kVibration:
      return "vibration";
    case ControlQuantity::kNoise:
      return "noise";
    case ControlQuantity::kPower:
      return "power";
  }
  return "?";
}

const std::vector<std::string>& ControlNames() {
  static const std::vector<std::string> names = {"vibration", "noise", "power", "vibration+noise",
                                                 "vibration+power"};
  return names;
}

std::vector<ControlQuantity> ParseControl(const std::string& name) {
  if (name == "vibration") return {ControlQuantity::kVibration};
  if (name == "noise") return {ControlQuantity::kNoise};
  if (name == "power") return {ControlQuantity::kPower};
  if (name == "vibration+noise") return {ControlQuantity::kVibration, ControlQuantity::kNoise};
  if (name == "vibration+power") return {ControlQuantity::kVibration, ControlQuantity::kPower};
  throw InputError(
      OptionMessage("RotorActiveSettings.control", OptionValue(name),
                    "must be one of vibration, noise, power, vibration+noise, vibration+power"));
}

int ControlVectorSize(ControlQuantity q) { return q == ControlQuantity::kPower ? 1 : 12; }

Eigen::VectorXd VibrationVector(const rotor::ForwardFlightResult& r) {
  Eigen::VectorXd z(12);
  for (int c = 0; c < 3; ++c) {
    z[2 * c] = r.vibratory_nd.force[c].cos;
    z[2 * c + 1] = r.vibratory_nd.force[c].sin;
    z[6 + 2 * c] = r.vibratory_nd.moment[c].cos;
    z[6 + 2 * c + 1] = r.vibratory_nd.moment[c].sin;
  }
  return z;
}

Eigen::MatrixXd VibrationWeights() { return ControlWeights(ControlQuantity::kVibration); }

Eigen::MatrixXd ControlWeights(ControlQuantity q, const LoadWeights& load_weights) {
  switch (q) {
    case ControlQuantity::kVibration: {
      Eigen::VectorXd d(12);
      for (int i = 0; i < 12; ++i) d[i] = load_weights[i / 2];
      return d.asDiagonal();
    }
    case ControlQuantity::kNoise:
      return Eigen::MatrixXd::Identity(12, 12);
    case ControlQuantity::kPower:
      return Eigen::MatrixXd::Identity(1, 1);
  }
  return {};
}

Eigen::MatrixXd NormalizedControlWeights(const std::vector<ControlQuantity>& control,
                                         const Eigen::VectorXd& z0, double w_alpha,
                                         const LoadWeights& load_weights) {
  std::vector<Eigen::MatrixXd> blocks;
  Eigen::Index at = 0, size = 0;
  for (ControlQuantity q : control) size += ControlVectorSize(q);
  if (control.empty() || z0.size() != size) {
    throw InputError(
        fmt::format("control weights: z0 has {} entries for a vector of {}", z0.size(), size));
  }
  for (ControlQuantity q : control) {
    const int n = ControlVectorSize(q);
    const Eigen::MatrixXd w = ControlWeights(q, load_weights);
    const Eigen::VectorXd z = z0.segment(at, n);
    const double j = z.dot(w * z);
    blocks.push_back(j > 0.0 ? Eigen::MatrixXd(w / j) : w);
    at += n;
  }
  if (blocks.size() == 1) return blocks.front();
  return CombinedWeights(blocks[0], blocks[1], w_alpha);
}

RotorPlant::RotorPlant(rotor::BladeAeroelasticModel& model, RotorPlantSetup setup)
    : model_(model), setup_(std::move(setup)) {
  if (model_.num_flaps() == 0) {
    throw InputError("the rotor HHC plant needs a blade model with flaps");
  }
  if (setup_.control.empty()) throw InputError("the rotor HHC plant needs a control vector");
  const bool noise =
      std::count(setup_.control.begin(), setup_.control.end(), ControlQuantity::kNoise) > 0;
  if (noise) {
    setup_.options.record_acoustic_sources = true;
    setup_.noise.carpet.points_per_side = 2;  // the microphone is what is controlled,
    setup_.noise.path = rotor::acoustics::AcousticPath::kCompact;  // by compact sources
  }
}

void RotorPlant::SetInput(const Eigen::VectorXd& u) {
  for (int k = 0; k < model_.num_flaps(); ++k) {
    rotor::FlapHarmonics h;
    for (int i = 0; i < kInputsPerFlap; ++i) h.amplitude_rad[i] = u[k * kInputsPerFlap + i] * kDeg;
    model_.SetFlapInput(k, h);
  }
}

Eigen::VectorXd RotorPlant::Measure(const rotor::ForwardFlightResult& r) const {
  Eigen::Index size = 0;
  for (ControlQuantity q : setup_.control) size += ControlVectorSize(q);
  Eigen::VectorXd z(size);
  Eigen::Index at = 0;
  for (ControlQuantity q : setup_.control) {
    switch (q) {
      case ControlQuantity::kVibration:
        z.segment(at, 12) = VibrationVector(r);
        break;
      case ControlQuantity::kNoise: {
        const rotor::acoustics::RotorNoiseInput in = rotor::acoustics::ResponseNoiseInput(
            r, model_, setup_.num_blades, setup_.thickness_ratio);
        const rotor::acoustics::RotorNoiseResult noise =
            rotor::acoustics::ComputeRotorNoise(in, setup_.noise);
        for (int h = 0; h < 12; ++h) z[at + h] = noise.nh[h];
        break;
      }
      case ControlQuantity::kPower:
        z[at] = power_reference_w_ != 0.0 ? r.power_w / power_reference_w_ : r.power_w;
        break;
    }
    at += ControlVectorSize(q);
  }
  return z;
}

Eigen::VectorXd RotorPlant::Seed(const Eigen::VectorXd& u, rotor::ForwardFlightResult response) {
  if (!response.converged() || response.final_state == nullptr) {
    throw InputError("the HHC plant's seed response is not converged");
  }
  power_reference_w_ = response.power_w;
  seed_u_ = u;
  seed_ = std::move(response);
  seed_z_ = Measure(seed_);
  starts_.emplace_back(u, seed_.final_state);
  return seed_z_;
}

std::shared_ptr<const rotor::ForwardFlightStart> RotorPlant::NearestStart(
    const Eigen::VectorXd& u) const {
  // The nearest input wins; on a tie the later start (the identification's finite differences
  // all start from the uncontrolled solve, each update from the update before).
  double best = std::numeric_limits<double>::infinity();
  std::shared_ptr<const rotor::ForwardFlightStart> start;
  for (const auto& [v, s] : starts_) {
    const double d = (v - u).squaredNorm();
    if (d <= best) {
      best = d;
      start = s;
    }
  }
  return start;
}

PlantResponse RotorPlant::operator()(const Eigen::VectorXd& u) { return Call(u, false); }

PlantResponse RotorPlant::Identify(const Eigen::VectorXd& u) {
  return Call(u, setup_.options.inflow == rotor::ForwardInflow::kFreeWake);
}

PlantResponse RotorPlant::Call(const Eigen::VectorXd& u, bool frozen) {
  RotorPlantCall call;
  call.u_deg = u;
  call.frozen_wake = frozen;
  auto finish = [&](PlantResponse p) {
    call.ok = p.ok;
    call.reason = p.reason;
    calls_.push_back(call);
    return p;
  };
  if (u.size() != kInputsPerFlap * model_.num_flaps()) {
    return finish(
        {false,
         {},
         fmt::format("the input has {} entries for {} flaps", u.size(), model_.num_flaps())});
  }
  auto describe = [&](const rotor::ForwardFlightResult& r) {
    call.revolutions = r.revolutions;
    call.wake_updates = r.wake_updates;
    call.wake_residual = r.wake_residual;
    call.periodicity_residual = r.periodicity_residual;
    call.trim_residual = 0.0;
    for (double v : r.trim_residuals)
      call.trim_residual = std::max(call.trim_residual, std::abs(v));
    call.j_v = r.j_v;
    call.power_w = r.power_w;
  };
  SetInput(u);
  if (!frozen && seed_u_.size() == u.size() && seed_u_ == u) {
    last_ = seed_;
    describe(last_);
    return finish({true, seed_z_, {}});
  }
  rotor::ForwardFlightOptions options = setup_.options;
  if (setup_.warm_start || frozen) options.initial_solution = NearestStart(u);
  if (frozen && options.initial_solution == nullptr) {
    return finish({false, {}, "a frozen-wake response needs a converged start (Seed)"});
  }
  options.freeze_wake = frozen;
  // A controlled input can take the wake–trim fixed point far from its start (noise control's
  // first update at standard needed more than the level's 30 updates): twice the budget. The
  // tolerance is the level's, so controlled and uncontrolled numbers stay comparable.
  options.wake_updates = 2 * setup_.options.wake_updates;
  ++solves_;
  call.solved = true;
  rotor::ForwardFlightResult r =
      rotor::SolveForwardFlight(model_, setup_.num_blades, setup_.reference_mass_kg_m,
                                setup_.flight, setup_.aircraft, options, setup_.cancel);
  if (!frozen && !r.converged() && options.initial_solution != nullptr &&
      r.termination != rotor::ResponseTermination::kCancelled) {
    // A large input step can leave the warm-started fixed point short of its tolerance within
    // the budget (the start's wake is far from the new one): once more from the cold start.
    const int revolutions = r.revolutions;
    options.initial_solution = nullptr;
    ++solves_;
    call.cold_retry = true;
    r = rotor::SolveForwardFlight(model_, setup_.num_blades, setup_.reference_mass_kg_m,
                                  setup_.flight, setup_.aircraft, options, setup_.cancel);
    r.revolutions += revolutions;
  }
  describe(r);
  if (!r.converged()) return finish({false, {}, r.message});
  if (power_reference_w_ == 0.0) power_reference_w_ = r.power_w;
  if (!frozen) starts_.emplace_back(u, r.final_state);
  PlantResponse response;
  try {
    response = {true, Measure(r), {}};
  } catch (const InputError& e) {
    response = {false, {}, fmt::format("noise vector: {}", e.what())};
  }
  if (!frozen) last_ = std::move(r);
  return finish(std::move(response));
}

}  // namespace rotorstudy::control
