// The rotor as the HHC plant; see rotor_plant.h.
#include "engine/control/rotor_plant.h"

#include <fmt/format.h>

#include <numbers>

#include "engine/control/flap_input.h"
#include "engine/core/errors.h"

namespace rotorstudy::control {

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

Eigen::MatrixXd VibrationWeights() {
  Eigen::VectorXd d(12);
  d << 1, 1, 1, 1, 1, 1, 10, 10, 10, 10, 10, 10;
  return d.asDiagonal();
}

RotorVibrationPlant::RotorVibrationPlant(rotor::BladeAeroelasticModel& model, RotorPlantSetup setup)
    : model_(model), setup_(std::move(setup)) {
  if (model_.num_flaps() == 0) {
    throw InputError("the rotor HHC plant needs a blade model with flaps");
  }
}

PlantResponse RotorVibrationPlant::operator()(const Eigen::VectorXd& u) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  if (u.size() != kInputsPerFlap * model_.num_flaps()) {
    return {false,
            {},
            fmt::format("the input has {} entries for {} flaps", u.size(), model_.num_flaps())};
  }
  for (int k = 0; k < model_.num_flaps(); ++k) {
    rotor::FlapHarmonics h;
    for (int i = 0; i < kInputsPerFlap; ++i) h.amplitude_rad[i] = u[k * kInputsPerFlap + i] * kDeg;
    model_.SetFlapInput(k, h);
  }
  ++solves_;
  last_ = rotor::SolveForwardFlight(model_, setup_.num_blades, setup_.reference_mass_kg_m,
                                    setup_.flight, setup_.aircraft, setup_.options, setup_.cancel);
  if (!last_.converged()) return {false, {}, last_.message};
  return {true, VibrationVector(last_), {}};
}

}  // namespace rotorstudy::control
