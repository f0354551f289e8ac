// Issue 13, item 2: every invalid option reads "Struct.field = value: rule" (engine/core/
// option_check.h), whichever area checks it; a spec key is told as the key the user wrote,
// "spec FILE:LINE: section.key = value: rule" (docs/spec.md, "Error messages").
#include <gtest/gtest.h>

#include <functional>
#include <regex>
#include <string>
#include <vector>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/problem/rotor/rotor_active_settings.h"
#include "engine/problem/rotor/rotor_evaluator.h"
#include "engine/problem/rotor/rotor_fidelity.h"
#include "engine/problem/rotor/rotor_noise_settings.h"
#include "engine/problem/rotor/structural_constraints.h"
#include "engine/problem/spec/study_spec.h"
#include "engine/rotor/aero/onera.h"
#include "engine/rotor/aero/strip_aero.h"
#include "engine/rotor/aeroelastic/aeroelastic_model.h"
#include "engine/rotor/aeroelastic/trailing_edge_flap.h"
#include "engine/rotor/response/forward_flight.h"
#include "engine/rotor/stability/hover_stability.h"
#include "engine/rotor/structure/beam_model.h"
#include "engine/rotor/structure/blade_section.h"
#include "engine/rotor/trim/propulsive_trim.h"
#include "engine/rotor/wake/rotor_wake.h"
#include "engine/sbo/doe/olh.h"
#include "engine/sbo/ego/infill_search.h"
#include "engine/sbo/ego/propose.h"
#include "engine/sbo/ego/stopping.h"
#include "engine/sbo/ego/weight_schedule.h"
#include "engine/sbo/gsa/sensitivity.h"
#include "engine/sbo/optimize/one_shot.h"
#include "engine/sbo/surrogates/surrogate.h"

namespace rotorstudy {
namespace {

// One invalid options value: the message its check gives, and the field it must name.
struct Case {
  std::string expected_prefix;  // "Struct.field = value: "
  std::function<std::string()> message;
};

template <typename Options>
std::string WhyOf(const Options& options) {
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  return why;
}

// Struct.field (members, indices) = value: rule, on one line.
const std::regex kForm(
    R"(^[A-Z][A-Za-z]*(\.[A-Za-z_][A-Za-z_0-9]*(\[[^\]]+\])?)+ = [^\n]+: [^\n]+$)");

TEST(OptionMessages, EveryAreaWritesStructFieldValueRule) {
  const std::vector<Case> cases = {
      // rotor: aerodynamics, structure, response, stability, wake
      {"OneraOptions.max_mach = 1.5: ",
       [] {
         rotor::OneraOptions o;
         o.max_mach = 1.5;
         return WhyOf(o);
       }},
      {"StripAeroOptions.air_density = -1: ",
       [] {
         rotor::StripAeroOptions o;
         o.air_density = -1.0;
         return WhyOf(o);
       }},
      {"AeroelasticOptions.num_strips = 1: ",
       [] {
         rotor::AeroelasticOptions o;
         o.num_strips = 1;
         return WhyOf(o);
       }},
      {"BeamModelOptions.gauss_points = 9: ",
       [] {
         rotor::BeamModelOptions o;
         o.gauss_points = 9;
         return WhyOf(o);
       }},
      {"SectionLayout.thickness_ratio = 0.7: ",
       [] {
         rotor::SectionLayout o;
         o.thickness_ratio = 0.7;
         return WhyOf(o);
       }},
      {"ForwardFlightOptions.azimuth_step_deg = 20: ",
       [] {
         rotor::ForwardFlightOptions o;
         o.azimuth_step_deg = 20.0;
         return WhyOf(o);
       }},
      {"WakeSettings.relaxation_factor = 2: ",
       [] {
         rotor::ForwardFlightOptions o;
         o.inflow = rotor::ForwardInflow::kFreeWake;
         o.wake.relaxation_factor = 2.0;
         return WhyOf(o);  // the nested struct names its own field
       }},
      {"HoverStabilityOptions.num_blades = 0: ",
       [] {
         rotor::HoverStabilityOptions o;
         o.num_blades = 0;
         return WhyOf(o);
       }},
      {"AircraftParameters.weight_coefficient = 0.5: ",
       [] {
         rotor::AircraftParameters o;
         o.weight_coefficient = 0.5;
         return WhyOf(o);
       }},
      {"TrailingEdgeFlap.span = 2: ",
       [] {
         rotor::TrailingEdgeFlap o;
         o.name = "outboard";
         o.span = 2.0;
         return WhyOf(o);
       }},
      // problem: noise, active control, structural constraints, fidelity
      {"RotorNoiseSettings.thickness_ratio = 0.5: ",
       [] {
         problem::RotorNoiseSettings o;
         o.thickness_ratio = 0.5;
         return WhyOf(o);
       }},
      {"CarpetOptions.points_per_side = 1: ",
       [] {
         problem::RotorNoiseSettings o;
         o.options.carpet.points_per_side = 1;
         return WhyOf(o);
       }},
      {"RotorActiveSettings.w_alpha = 2: ",
       [] {
         problem::RotorActiveSettings o;
         o.w_alpha = 2.0;
         return WhyOf(o);
       }},
      {"StructuralConstraintOptions.autorotation_fraction = 1.5: ",
       [] {
         problem::StructuralConstraintOptions o;
         o.autorotation_fraction = 1.5;
         return WhyOf(o);
       }},
      {"RotorActiveSettings.enabled = true: ",
       [] {
         problem::RotorEvaluatorOptions o;
         o.active.enabled = true;  // without flaps
         return WhyOf(o);
       }},
      {"ForwardFlightOptions.trim_tolerance = -1: ",
       [] {
         Fidelity f;
         f.level = "standard";
         f.settings["trim_tolerance"] = -1.0;
         try {
           problem::ResolveRotorFidelity(f);
         } catch (const InputError& e) {
           // The level the setting came from, then the struct's message.
           const std::string what = e.what();
           const std::string source = "fidelity standard: ";
           if (what.rfind(source, 0) != 0) return "no fidelity prefix: " + what;
           return what.substr(source.size());
         }
         return std::string("no error");
       }},
      // sbo: EGO, search, fits, stopping, schedules, sampling, sensitivity, optimization
      {"EgoSettings.batch_size = 0: ",
       [] {
         sbo::EgoSettings o;
         o.batch_size = 0;
         return WhyOf(o);
       }},
      {"InfillSearchOptions.initial_step = 0.9: ",
       [] {
         sbo::EgoSettings o;
         o.search.initial_step = 0.9;
         return WhyOf(o);
       }},
      {"FitOptions.kriging.local_starts = -1: ",
       [] {
         sbo::FitOptions o;
         o.kriging.local_starts = -1;
         return WhyOf(o);
       }},
      {"FitOptions.ensemble.d2 = 1: ",
       [] {
         sbo::FitOptions o;
         o.ensemble.d2 = 1.0;
         return WhyOf(o);
       }},
      {"StoppingRules.max_iterations = -1: ",
       [] {
         sbo::StoppingRules o;
         o.max_iterations = -1;
         return WhyOf(o);
       }},
      {"WeightSchedule.stages[0].w = 3: ",
       [] {
         sbo::WeightSchedule o;
         o.stages = {sbo::WeightStage{}};
         o.stages[0].w = 3.0;
         return WhyOf(o);
       }},
      {"OlhOptions.p = 0: ",
       [] {
         sbo::OlhOptions o;
         o.p = 0;
         return WhyOf(o);
       }},
      {"SobolOptions.confidence_level = 2: ",
       [] {
         sbo::SobolOptions o;
         o.confidence_level = 2.0;
         return WhyOf(o);
       }},
      {"OneShotOptions.islands = 0: ",
       [] {
         sbo::OneShotOptions o;
         o.islands = 0;
         return WhyOf(o);
       }},
  };
  for (const Case& c : cases) {
    const std::string why = c.message();
    EXPECT_EQ(why.rfind(c.expected_prefix, 0), 0u) << "expected " << c.expected_prefix << "...\n"
                                                   << "     got " << why;
    EXPECT_TRUE(std::regex_match(why, kForm)) << why;
  }
}

TEST(OptionMessages, OptionValueQuotesTextAndPrintsNumbersExactly) {
  EXPECT_EQ(OptionMessage("A.b", OptionValue(std::string("x")), "rule"), "A.b = 'x': rule");
  EXPECT_EQ(OptionValue(0.1), "0.1");
  EXPECT_EQ(OptionValue(1e300), "1e+300");
  EXPECT_EQ(OptionValue(true), "true");
  std::string why;
  EXPECT_FALSE(OptionCheck("A", &why).Fail("b", 3, "must be < 3"));
  EXPECT_EQ(why, "A.b = 3: must be < 3");
  EXPECT_FALSE(OptionCheck("A", nullptr).Fail("b", 3, "must be < 3"));  // no message wanted
  EXPECT_EQ(FlagMessage("--fix-at", OptionValue("middle"), "is not optimum or center"),
            "--fix-at: 'middle' is not optimum or center");
}

// A spec key checked by the reader or by its section's struct is told as the user wrote it.
TEST(OptionMessages, SpecMessagesNameTheKeyTheUserWrote) {
  const std::string rotor =
      "[study]\nname = \"r\"\nseed = 1\n[problem]\nkind = \"rotor\"\nconfiguration = 1\n";
  const std::string branin =
      "[study]\nname = \"b\"\nseed = 1\n[problem]\nkind = \"benchmark\"\nfunction = \"branin\"\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {branin + "[ego]\nbatch = 0\n", "spec s.toml:8: ego.batch = 0: not in [1, "},
      {branin + "[ego]\nvariant = \"best\"\n",
       "spec s.toml:8: ego.variant = 'best': is not weif, ei or ga-updating"},
      {rotor + "[noise]\ncarpet_depth = -1.0\n",
       "spec s.toml:8: noise.carpet_depth = -1: must be > 0"},
      {rotor + "[noise]\nthickness_ratio = 0.5\n",
       "spec s.toml:8: noise.thickness_ratio = 0.5: must be in (0, 0.3]"},
      {rotor + "[constraints]\nip_ratio_min = 1.5\n",
       "spec s.toml:8: constraints.ip_ratio_min = 1.5: must be in (0, 1]"},
      {rotor + "[flaps]\nlayout = \"plain\"\nspan = 2.0\n",
       "spec s.toml:9: flaps.span = 2: must be in (0, 1]"},
      {rotor + "[flaps]\nlayout = \"plain\"\n[active]\nw_alpha = 2.0\n",
       "spec s.toml:10: active.w_alpha = 2: must be in [0, 1]"},
  };
  for (const auto& [text, expected] : cases) {
    try {
      problem::ParseStudySpec(text, "s.toml", "/");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const SpecError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(expected, 0), 0u)
          << "expected " << expected << "...\n     got " << e.what();
    }
  }
}

}  // namespace
}  // namespace rotorstudy
