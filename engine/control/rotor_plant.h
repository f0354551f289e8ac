// The rotor as the plant of the HHC controller (issue 17, item 2; seed §7.5): a flap input u
// (flap_input.h, degrees, 8 per flap) is set on the blade model's flaps and the trimmed periodic
// forward flight is solved again; the vibration vector z_VR is the cos and sin components of the
// six 4/rev hub loads (Eq. 7.66, nondimensional by m0Ω²R² and m0Ω²R³ as J_V), weighted by Q_VR.
// Each plant call is a full re-solve from the model's start (no warm start yet).
#pragma once

#include <Eigen/Core>
#include <atomic>

#include "engine/control/hhc_controller.h"
#include "engine/rotor/response/forward_flight.h"

namespace rotorstudy::control {

// z_VR = [F4X c, F4X s, F4Y c, F4Y s, F4Z c, F4Z s, M4X c, …, M4Z s] of a solved response.
Eigen::VectorXd VibrationVector(const rotor::ForwardFlightResult& response);

// Q_VR of seed Eq. 10.1, diag(1, 1, 1, 10, 10, 10) on the loads, each on its cos and sin entry.
Eigen::MatrixXd VibrationWeights();

struct RotorPlantSetup {
  int num_blades = 4;
  double reference_mass_kg_m = 5.57;  // m0
  rotor::FlightCondition flight;
  rotor::AircraftParameters aircraft;
  rotor::ForwardFlightOptions options;
  const std::atomic<bool>* cancel = nullptr;
};

// Solves `model` (which must have flaps) for each input; `last()` is the latest response.
class RotorVibrationPlant {
 public:
  // Throws InputError when the model has no flaps.
  RotorVibrationPlant(rotor::BladeAeroelasticModel& model, RotorPlantSetup setup);
  PlantResponse operator()(const Eigen::VectorXd& u_deg);
  Plant AsPlant() {
    return [this](const Eigen::VectorXd& u) { return (*this)(u); };
  }
  const rotor::ForwardFlightResult& last() const { return last_; }
  int solves() const { return solves_; }

 private:
  rotor::BladeAeroelasticModel& model_;
  RotorPlantSetup setup_;
  rotor::ForwardFlightResult last_;
  int solves_ = 0;
};

}  // namespace rotorstudy::control
