// Pipeline stage: the carpet and skid-microphone acoustics of the trimmed revolution (issue 16;
// seed Ch. V, Eq. 7.2, Eq. 7.67); see rotor_evaluation_stages.h.
#include <fmt/format.h>

#include <cmath>

#include "engine/core/errors.h"
#include "engine/problem/rotor/rotor_evaluation_stages.h"
#include "engine/rotor/acoustics/section_history.h"

namespace rotorstudy::problem {

namespace ac = rotor::acoustics;

StageResult NoiseStage(const RotorDesignContext&, RotorEvaluationState& state) {
  const RotorNoiseSettings& settings = state.options->noise;
  if (!settings.AppliesTo(state.condition_name)) return std::nullopt;
  if (state.Cancelled()) return EvaluationResult::Failed("cancelled");
  const rotor::ForwardFlightResult& ff = state.forward_flight;
  const rotor::BladeAeroelasticModel& model = *state.model;
  const rotor::RotorParameters& rotor = state.problem->configuration().rotor();
  const int n = static_cast<int>(ff.acoustic_sources.size());
  const int ns = model.num_strips();
  if (n == 0 || n != static_cast<int>(ff.psi.size())) {
    return state.FailedWithDetail("acoustics: the forward flight recorded no acoustic sources");
  }
  std::vector<ac::StripGeometry> strips;
  for (const rotor::AeroStrip& s : model.strips()) {
    strips.push_back({model.chord(), s.width_m, settings.thickness_ratio});
  }
  std::vector<ac::SectionPose> poses(static_cast<std::size_t>(n) * ns);
  for (int k = 0; k < n; ++k) {
    // Rotating → non-rotating hub frame: a turn by ψ about k̂ (as RotatingToFixed; written out
    // rather than Eigen::AngleAxisd, whose product differs in the last bits of the stored outputs).
    const double c = std::cos(ff.psi[k]), sn = std::sin(ff.psi[k]);
    Eigen::Matrix3d to_fixed;
    to_fixed << c, -sn, 0.0, sn, c, 0.0, 0.0, 0.0, 1.0;
    for (int i = 0; i < ns; ++i) {
      const rotor::StripAcousticSample& s = ff.acoustic_sources[k][i];
      ac::SectionPose& p = poses[static_cast<std::size_t>(k) * ns + i];
      p.position = to_fixed * s.quarter_chord;
      p.axes = to_fixed * s.axes;
      p.force_per_span = to_fixed * s.force_per_span;
    }
  }
  ac::RotorNoiseInput in;
  in.rotor_speed = model.omega();
  in.radius = model.radius();
  in.num_blades = rotor.num_blades;
  in.num_azimuths = n;
  in.num_strips = ns;
  in.sections = ac::SectionStatesFromPoses(in.rotor_speed, n, strips, poses);
  // Hub velocity relative to the air in the hub frame (î aft, k̂ up along the shaft): the free
  // stream seen by the rotor is ΩR(µ, 0, −λ_c) (ForwardFlightResult), the hub moves against it.
  const double tip_speed = model.omega() * model.radius();
  in.hub_velocity = tip_speed * Eigen::Vector3d(-ff.rotor_advance_ratio, 0.0, ff.climb_inflow);
  in.medium.sound_speed = model.options().speed_of_sound;
  in.medium.density = model.options().air_density;

  ac::RotorNoiseOptions options = settings.options;
  options.path = settings.PathAt(state.fidelity.level);
  // A horizontal plane: î_nr turned toward −k̂_nr by the forward shaft tilt αR.
  options.carpet.tilt_about_y_rad = settings.carpet_horizontal ? -ff.trim.shaft_angle : 0.0;
  try {
    state.noise = ac::ComputeRotorNoise(in, options);
  } catch (const InputError& e) {
    return state.FailedWithDetail(fmt::format("acoustics: {}", e.what()));
  }
  return std::nullopt;
}

}  // namespace rotorstudy::problem
