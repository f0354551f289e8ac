// Structural evaluation of rotor designs; see structure_evaluator.h.
#include "engine/problem/rotor/structure_evaluator.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"

namespace rotorstudy::problem {

namespace {

// Bumped whenever the structural model changes what it returns for a design.
constexpr int kStructureModelVersion = 1;

constexpr const char* kModeNames[8] = {"f1", "f2", "f3", "l1", "l2", "t1", "t2", "a1"};
constexpr const char* kModeText[8] = {"first flap",     "second flap", "third flap",
                                      "first lag",      "second lag",  "first torsion",
                                      "second torsion", "first axial"};

}  // namespace

bool StructuralOptions::IsValid(std::string* why) const {
  if (!analysis.IsValid(why) || !constraints.IsValid(why)) return false;
  const rotor::ModalSelection& m = analysis.modes;
  if (m.flap < 3 || m.lag < 2 || m.torsion < 2 || m.axial < 1) {
    return OptionCheck("StructuralOptions", why)
        .FailText("analysis.modes.flap/lag/torsion/axial",
                  fmt::format("{}/{}/{}/{}", m.flap, m.lag, m.torsion, m.axial),
                  "must keep at least 3 flap, 2 lag, 2 torsion and 1 axial mode");
  }
  return true;
}

std::vector<OutputSpec> StructuralOutputSpecs() {
  std::vector<OutputSpec> specs;
  for (int k = 0; k < 8; ++k) {
    specs.push_back({fmt::format("omega_{}", kModeNames[k]), "1/rev",
                     fmt::format("{} rotating frequency per rev", kModeText[k])});
  }
  for (int k = 0; k < 8; ++k) {
    specs.push_back({fmt::format("freq_{}_hz", kModeNames[k]), "Hz",
                     fmt::format("{} rotating frequency", kModeText[k])});
  }
  specs.push_back({"blade_mass_kg", "kg", "mass of one blade from root to tip"});
  specs.push_back({"ip_kgm2", "kg m^2", "rotor polar mass moment of inertia about the shaft"});
  specs.push_back({"ip_ratio", "-", "IP / IP0 of the baseline (Eq. 7.8)"});
  specs.push_back({"margin_l1_lower", "-", "1 - omega_l1 / lower bound (Eq. 7.7, <= 0 feasible)"});
  specs.push_back({"margin_l1_upper", "-", "omega_l1 / upper bound - 1 (Eq. 7.6)"});
  specs.push_back({"margin_f1_lower", "-", "1 - omega_f1 / lower bound (Eq. 8.5)"});
  specs.push_back({"margin_f1_upper", "-", "omega_f1 / upper bound - 1 (Eq. 8.5)"});
  specs.push_back({"margin_t1_lower", "-", "1 - omega_t1 / lower bound (Eq. 8.6)"});
  specs.push_back({"margin_t1_upper", "-", "omega_t1 / upper bound - 1 (Eq. 8.6)"});
  specs.push_back({"margin_resonance", "-",
                   "max over retained modes of 1 - distance to nearest n/rev / clearance"});
  specs.push_back({"margin_autorotation", "-", "1 - IP / (fraction IP0) (Eq. 7.8)"});
  specs.push_back({"margin_side", "-", "largest side-constraint violation / range (Eqs. 8.1-8.3)"});
  specs.push_back({"margin_structural", "-", "largest of the structural margins"});
  return specs;
}

std::vector<std::pair<std::string, double>> StructuralOutputs::Named() const {
  const std::vector<OutputSpec> specs = StructuralOutputSpecs();
  std::vector<double> v(per_rev.begin(), per_rev.end());
  v.insert(v.end(), hz.begin(), hz.end());
  const StructuralMargins& m = margins;
  v.insert(v.end(),
           {blade_mass_kg, ip_kgm2, ip_ratio, m.l1_lower, m.l1_upper, m.f1_lower, m.f1_upper,
            m.t1_lower, m.t1_upper, m.resonance, m.autorotation, m.side, m.Max()});
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t i = 0; i < specs.size(); ++i) out.emplace_back(specs[i].name, v[i]);
  return out;
}

StructuralProblem::StructuralProblem(int configuration, rotor::BaselineVariant variant,
                                     StructuralOptions options)
    : configuration_(configuration, variant), options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError(why);
  sections_ =
      std::make_shared<const rotor::BladeSectionModel>(configuration_.rotor().section_layout);
  const rotor::BladeDefinition blade = configuration_.Blade(configuration_.Baseline(), sections_);
  const rotor::BeamModel baseline(blade, options_.analysis.beam);
  ip0_ = configuration_.rotor().num_blades * baseline.PolarMomentKgm2();
}

rotor::BladeAnalysis StructuralProblem::Analyze(const DesignVector& x,
                                                double rotor_speed_rad_s) const {
  rotor::BladeDefinition blade = configuration_.Blade(x, sections_);
  blade.rotor_speed_rad_s = rotor_speed_rad_s;
  return rotor::AnalyzeBlade(blade, options_.analysis);
}

StructuralOutputs StructuralProblem::Evaluate(const DesignVector& x) const {
  return Evaluate(x, configuration_.Distributions(x));
}

StructuralOutputs StructuralProblem::Evaluate(const DesignVector& x,
                                              const rotor::SpanwiseDesign& spanwise) const {
  StructuralOutputs out;
  const double side = SideConstraintMargin(configuration_.space(), x.values());
  rotor::BladeDefinition blade =
      rotor::MakeDesignBlade(configuration_.rotor(), spanwise, sections_);
  blade.rotor_speed_rad_s = configuration_.rotor().OmegaRadPerS();
  out.analysis = rotor::AnalyzeBlade(blade, options_.analysis);
  if (!out.analysis.ok) {
    out.message = out.analysis.message;
    return out;
  }
  const rotor::FreeVibrationSummary& v = out.analysis.vibration;
  const std::pair<rotor::ModeType, int> order[8] = {
      {rotor::ModeType::kFlap, 1},    {rotor::ModeType::kFlap, 2}, {rotor::ModeType::kFlap, 3},
      {rotor::ModeType::kLag, 1},     {rotor::ModeType::kLag, 2},  {rotor::ModeType::kTorsion, 1},
      {rotor::ModeType::kTorsion, 2}, {rotor::ModeType::kAxial, 1}};
  for (int k = 0; k < 8; ++k) {
    const rotor::Mode* mode = v.Find(order[k].first, order[k].second);
    out.per_rev[k] = mode->per_rev;
    out.hz[k] = mode->frequency_hz;
  }
  out.blade_mass_kg = out.analysis.blade_mass_kg;
  out.ip_kgm2 = configuration_.rotor().num_blades * out.analysis.polar_moment_kgm2;
  out.ip_ratio = out.ip_kgm2 / ip0_;
  out.margins =
      ComputeStructuralMargins(out.per_rev, out.ip_kgm2, ip0_, side, options_.constraints);
  for (const auto& [name, value] : out.Named()) {
    if (!std::isfinite(value)) {
      out.message = fmt::format("output {} is not finite", name);
      return out;
    }
  }
  out.ok = true;
  out.message.clear();
  return out;
}

StructuralOutputs EvaluateStructure(int configuration, const DesignVector& x,
                                    rotor::BaselineVariant variant,
                                    const StructuralOptions& options) {
  return StructuralProblem(configuration, variant, options).Evaluate(x);
}

RotorStructureEvaluator::RotorStructureEvaluator(int configuration, rotor::BaselineVariant variant,
                                                 StructuralOptions options)
    : problem_(configuration, variant, std::move(options)) {}

std::string RotorStructureEvaluator::Identity() const {
  const StructuralOptions& o = problem_.options();
  const rotor::BeamModelOptions& b = o.analysis.beam;
  std::string nodes;
  for (double s : b.node_fractions) nodes += FormatExact(s) + ";";
  const FrequencyBounds& f = o.constraints.bounds;
  return fmt::format(
      "rotor-structure/{} configuration={} variant={} elements={} nodes={} gauss={} rotary={} "
      "modes={},{},{},{} lag=[{},{}] flap=[{},{}] torsion=[{},{}] clearance={} autorotation={}",
      kStructureModelVersion, problem_.configuration().number(),
      rotor::ToString(problem_.configuration().variant()), b.num_elements, nodes, b.gauss_points,
      b.rotary_inertia ? 1 : 0, o.analysis.modes.flap, o.analysis.modes.lag,
      o.analysis.modes.torsion, o.analysis.modes.axial, FormatExact(f.lag_lower),
      FormatExact(f.lag_upper), FormatExact(f.flap_lower), FormatExact(f.flap_upper),
      FormatExact(f.torsion_lower), FormatExact(f.torsion_upper),
      FormatExact(o.constraints.resonance_clearance_per_rev),
      FormatExact(o.constraints.autorotation_fraction));
}

const DesignSpace& RotorStructureEvaluator::Space() const {
  return problem_.configuration().space();
}

std::vector<OutputSpec> RotorStructureEvaluator::Outputs() const { return StructuralOutputSpecs(); }

EvaluationResult RotorStructureEvaluator::Evaluate(const DesignVector& x, const Condition&,
                                                   const Fidelity&) {
  const StructuralOutputs out = problem_.Evaluate(x);
  if (!out.ok) return EvaluationResult::Failed(out.message);
  return EvaluationResult::Ok(out.Named());
}

std::vector<std::string> RotorStructureEvaluator::CheapConstraintNames() const {
  std::vector<std::string> names;
  for (const OutputSpec& o : StructuralOutputSpecs()) {
    if (o.name.rfind("margin_", 0) == 0 && o.name != "margin_structural") names.push_back(o.name);
  }
  return names;
}

std::vector<double> RotorStructureEvaluator::CheapConstraintValues(const DesignVector& x) {
  const std::vector<std::string> names = CheapConstraintNames();
  std::vector<double> values(names.size(), std::numeric_limits<double>::quiet_NaN());
  const StructuralOutputs out = problem_.Evaluate(x);
  if (!out.ok) return values;
  const auto named = out.Named();
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (const auto& [name, value] : named) {
      if (name == names[i]) values[i] = value;
    }
  }
  return values;
}

std::vector<double> RotorStructureEvaluator::DesignTolerances() const {
  constexpr double kThickness = 0.5e-3;                            // m (seed §8.3)
  constexpr double kMassFraction = 0.05;                           // of m0 (seed §8.3)
  constexpr double kTwist = 0.1 * 3.14159265358979323846 / 180.0;  // rad
  std::vector<double> tolerances;
  for (const DesignVariable& v : Space().variables()) {
    if (v.units == "m") {
      tolerances.push_back(kThickness);
    } else if (v.units == "kg/m") {
      tolerances.push_back(kMassFraction * problem_.configuration().rotor().reference_mass_kg_m);
    } else {
      tolerances.push_back(kTwist);
    }
  }
  return tolerances;
}

}  // namespace rotorstudy::problem
