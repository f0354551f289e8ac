// Noise of a rotor in periodic motion at the carpet plane and the skid microphone (issue 16
// items 2–3): section states → compact or panel sources → Farassat 1A at every observer → BVI
// band (6th–40th BPF), J_N (seed Eq. 7.2) and its smooth variant, the loudest carpet point, and
// NH06–NH17 at the microphone (Eq. 7.67). Frame: non-rotating hub frame (observer_march.h);
// SI units, levels in dB re 20 µPa.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "engine/rotor/acoustics/bpf_harmonics.h"
#include "engine/rotor/acoustics/carpet.h"
#include "engine/rotor/acoustics/section_sources.h"
#include "engine/rotor/acoustics/source_state.h"

namespace rotorstudy::rotor::acoustics {

enum class AcousticPath : int {
  kCompact = 0,  // one point source per strip (force and displaced volume)
  kPanel = 1,    // NACA panels with the flat-plate chordwise loading (section_sources.h)
};
const char* ToString(AcousticPath path);

struct RotorNoiseOptions {
  double threshold_db = 110.0;   // T_NL of Eq. 7.2 [dB re 20 µPa]
  double smooth_width_db = 1.0;  // w of j_n_smooth (carpet.h) [dB]
  // Plane geometry; tilt_about_y_rad is set by the caller (the shaft tilt, for a horizontal one).
  CarpetOptions carpet;
  // Skid microphone in units of R, hub frame (PHYSICS.md §3 row 2).
  Eigen::Vector3d microphone_radii = Eigen::Vector3d(0.3, 0.25, -0.55);
  AcousticPath path = AcousticPath::kCompact;
  int chordwise_panels = 16;          // per side, panel path only
  int samples_per_revolution = 1024;  // observer samples M (a multiple of B; 40 B < M/2)
  bool IsValid(std::string* message) const;
};

struct RotorNoiseInput {
  double rotor_speed = 0.0;  // Ω [rad/s]
  double radius = 0.0;       // R [m]
  int num_blades = 4;
  int num_azimuths = 0;  // N samples of the revolution
  int num_strips = 0;
  // sections[k·num_strips + i]: strip i of the reference blade at ψ_k = 2πk/N (hub frame).
  std::vector<SectionState> sections;
  Eigen::Vector3d hub_velocity = Eigen::Vector3d::Zero();  // hub frame, relative to the air [m/s]
  AcousticMedium medium;
};

struct RotorNoiseResult {
  RotorNoiseOptions options;                   // as used (path, carpet tilt)
  std::vector<Eigen::Vector3d> carpet_points;  // hub frame [m], CarpetObservers order
  std::vector<double> carpet_bvi_rms_pa;       // BVI band rms per carpet point [Pa]
  std::vector<double> carpet_bvi_db;           // the same in dB
  double j_n = 0.0;                            // Eq. 7.2 [Pa]
  double j_n_smooth = 0.0;                     // soft threshold (carpet.h) [Pa]
  CarpetMaximum loudest;                       // the carpet's loudest point (index, level)
  // Its in-plane coordinates (x aft, y starboard, before the tilt) [m].
  double loudest_x_m = 0.0, loudest_y_m = 0.0;
  Eigen::Vector3d microphone = Eigen::Vector3d::Zero();  // hub frame [m]
  std::array<double, 12> nh{};                           // NH06 … NH17 amplitudes [Pa]
  std::array<BpfHarmonic, 12> nh_components{};           // their cos and sin parts [Pa]
  double microphone_bvi_db = 0.0;                        // its BVI band [dB]
  ObserverRecord microphone_record;                      // one revolution at the microphone
};

// Throws InputError for invalid options or input, or when a source is not subsonic toward an
// observer (observer_march.h).
RotorNoiseResult ComputeRotorNoise(const RotorNoiseInput& input, const RotorNoiseOptions& options);

// BPF harmonics 0 … max_harmonic (bpf_harmonics.h) of the total pressure at each observer (hub
// frame [m], flying with the hub) by the path of `options`; the carpet and the microphone of the
// options are not computed. The HHC plant's noise vectors use it (engine/control/rotor_plant.h).
// Throws as ComputeRotorNoise.
std::vector<std::vector<BpfHarmonic>> ObserverHarmonics(
    const RotorNoiseInput& input, const RotorNoiseOptions& options,
    const std::vector<Eigen::Vector3d>& observers, int max_harmonic);

}  // namespace rotorstudy::rotor::acoustics
