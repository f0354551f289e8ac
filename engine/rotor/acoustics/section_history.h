// Section states of a blade in periodic motion from its poses and loads alone: the rotor
// evaluator knows, at every azimuth sample of the trimmed revolution, where each strip is, how it
// is oriented and what force it carries; velocities, accelerations, jerks, angular rates and
// force rates follow by periodic differences (4th order in Δψ, PeriodicDerivative). Frame: the
// non-rotating hub frame of observer_march.h; SI units.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/rotor/acoustics/section_sources.h"

namespace rotorstudy::rotor::acoustics {

// One strip at one azimuth sample.
struct SectionPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // quarter chord [m]
  // Columns ê_c (leading → trailing edge), ê_n (upper normal), ê_s (outboard); orthonormal.
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d force_per_span = Eigen::Vector3d::Zero();  // on the blade [N/m]
};

// The strips' geometry that does not change over the revolution.
struct StripGeometry {
  double chord = 0.0;             // c [m]
  double span = 0.0;              // Δr [m]
  double thickness_ratio = 0.12;  // t/c of the NACA 00xx section
};

// poses[k·num_strips + i]: strip i at ψ_k = 2πk/N, N = num_azimuths (≥ 8), Ω = rotor_speed
// [rad/s]. Angular velocity from the axes, ω× = ȦAᵀ (its skew part), then dω/dτ by the same
// differences. Throws InputError on a size mismatch.
std::vector<SectionState> SectionStatesFromPoses(double rotor_speed, int num_azimuths,
                                                 const std::vector<StripGeometry>& strips,
                                                 const std::vector<SectionPose>& poses);

}  // namespace rotorstudy::rotor::acoustics
