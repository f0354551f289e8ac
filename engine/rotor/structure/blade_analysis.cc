// FE model + free vibration + modal model of one blade; see blade_analysis.h.
#include "engine/rotor/structure/blade_analysis.h"

#include "engine/core/errors.h"

namespace rotorstudy::rotor {

bool BladeAnalysisOptions::IsValid(std::string* why) const {
  return beam.IsValid(why) && modes.IsValid(why);
}

BladeAnalysis AnalyzeBlade(const BladeDefinition& blade, const BladeAnalysisOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  BladeAnalysis out;
  auto fe = std::make_shared<const BeamModel>(blade, options.beam);
  out.fe = fe;
  out.blade_mass_kg = fe->BladeMassKg();
  out.polar_moment_kgm2 = fe->PolarMomentKgm2();
  out.vibration = SolveFreeVibration(*fe, blade.OmegaB());
  if (!out.vibration.ok) {
    out.message = "free vibration: " + out.vibration.message;
    return out;
  }
  if (options.build_modal_model) {
    ModalModelSummary modal = BuildModalModel(*fe, out.vibration, options.modes);
    if (!modal.ok) {
      out.message = "modal model: " + modal.message;
      return out;
    }
    out.modal = std::move(modal.model);
  } else {
    // The retained modes must exist even without the reduced model.
    for (const auto& [type, n] : {std::pair{ModeType::kFlap, options.modes.flap},
                                  std::pair{ModeType::kLag, options.modes.lag},
                                  std::pair{ModeType::kTorsion, options.modes.torsion},
                                  std::pair{ModeType::kAxial, options.modes.axial}}) {
      if (n > 0 && out.vibration.Find(type, n) == nullptr) {
        out.message = std::string("no ") + std::string(ToString(type)) + " mode " +
                      std::to_string(n) + " among the FE modes";
        return out;
      }
    }
  }
  out.ok = true;
  out.message.clear();
  return out;
}

}  // namespace rotorstudy::rotor
