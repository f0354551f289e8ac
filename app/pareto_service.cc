// The Pareto set of a study's evaluations; see pareto_service.h.
#include "app/pareto_service.h"

#include <fmt/format.h>

#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>

#include "app/ego_history.h"
#include "app/open_store.h"
#include "engine/core/errors.h"
#include "engine/problem/spec/study_spec.h"
#include "engine/sbo/ego/iteration_decisions.h"
#include "store/ego_store.h"

namespace rotorstudy::app {
namespace {

// The reference an EGO run of the study uses for these objectives, if any: the spec's [ego]
// reference_point when it has one entry per objective and the objectives are the study's own,
// else that of the latest EGO run on the same objectives (ReferencePoint of its initial designs).
std::optional<std::pair<Eigen::VectorXd, sbo::ReferenceRule>> DefaultReference(
    store::Connection& db, const store::StudyRecord& study, const EgoRunSettings& settings,
    bool default_objectives) {
  const std::size_t m = settings.objectives.size();
  const problem::StudySpec spec =
      problem::ParseStudySpec(study.spec_text, study.name, study.spec_dir);
  if (default_objectives && spec.ego.reference_point.size() == m) {
    return std::pair{Eigen::Map<const Eigen::VectorXd>(spec.ego.reference_point.data(),
                                                       static_cast<Eigen::Index>(m))
                         .eval(),
                     sbo::ReferenceRule::kSpec};
  }
  const std::optional<store::EgoRunRecord> latest = store::LatestEgoRun(db, study.id);
  if (!latest) return std::nullopt;
  const EgoRunSettings run = EgoRunSettings::FromJson(nlohmann::json::parse(latest->settings_json));
  if (run.objectives.size() != m) return std::nullopt;
  for (std::size_t k = 0; k < m; ++k) {
    if (run.objectives[k].Label(true) != settings.objectives[k].Label(true)) return std::nullopt;
  }
  const EgoHistory initial = BuildEgoHistory(db, study, *latest, run, {}, 0);
  const Eigen::VectorXd reference =
      sbo::ReferencePoint(initial.history, initial.initial_rows, run.spec.reference_point,
                          MakeBaseEgoSettings(run).feasibility_tolerance);
  if (!reference.allFinite()) return std::nullopt;
  return std::pair{reference, sbo::ReferenceRule::kEgoRun};
}

// The analysis of ComputeParetoSet without recording it (pareto_set_id stays 0).
ParetoOutcome AnalyzePareto(store::Connection& db, const ParetoRequest& request) {
  ParetoOutcome out;
  out.study = store::LoadStudy(db, request.study);
  const store::StudyRecord& study = out.study;
  EgoRunSettings settings;
  // Objectives: "output" or "output@condition", else every objective at every condition.
  if (request.objectives.empty()) {
    for (const auto& c : study.conditions) {
      for (const auto& o : study.Objectives()) settings.objectives.push_back({o, c.condition.name});
    }
  } else {
    for (const auto& text : request.objectives) {
      const auto at = text.find('@');
      const std::string output = text.substr(0, at);
      bool known = false;
      for (const auto& o : study.outputs) known = known || o.spec.name == output;
      if (!known)
        throw InputError(fmt::format("'{}' is not an output of study '{}'", output, study.name));
      if (at == std::string::npos) {
        for (const auto& c : study.conditions)
          settings.objectives.push_back({output, c.condition.name});
      } else {
        settings.objectives.push_back({output, text.substr(at + 1)});
      }
    }
  }
  if (settings.objectives.size() < 2) {
    throw InputError(
        fmt::format("a Pareto set needs at least two objectives; study '{}' has {} "
                    "(name them with --objectives a,b)",
                    study.name, settings.objectives.size()));
  }
  for (const auto& name : study.Constraints()) {
    for (const auto& c : study.conditions) settings.constraints.push_back({name, c.condition.name});
  }
  store::EgoRunRecord everything;
  everything.initial_cutoff = std::numeric_limits<std::int64_t>::max();
  const EgoHistory h = BuildEgoHistory(db, study, everything, settings, {}, 0);
  out.usable = sbo::FeasibleRows(h.history, 0.0);
  for (bool u : out.usable) out.usable_count += u ? 1 : 0;
  if (out.usable_count == 0)
    throw InputError(fmt::format("study '{}' has no feasible evaluation", study.name));
  const int m = static_cast<int>(settings.objectives.size());
  if (!request.reference.empty()) {
    if (static_cast<int>(request.reference.size()) != m) {
      throw UsageError(
          fmt::format("--reference has {} values for {} objectives", request.reference.size(), m));
    }
    out.reference = Eigen::Map<const Eigen::VectorXd>(request.reference.data(), m);
    out.reference_rule = sbo::ToString(sbo::ReferenceRule::kExplicit);
  } else if (const auto run = DefaultReference(db, study, settings, request.objectives.empty())) {
    // The reference `ego run` reports its hypervolume against, so both report the same number.
    out.reference = run->first;
    out.reference_rule = sbo::ToString(run->second);
  } else {
    out.reference = sbo::NadirReference(h.history.objectives, 0.1, out.usable);
    out.reference_rule = sbo::ToString(sbo::ReferenceRule::kNadirMargin);
  }
  out.set = sbo::AnalyzePareto(h.history.objectives, out.reference, out.usable);
  const bool show_conditions = settings.ShowConditions();
  for (const auto& o : settings.objectives) {
    out.objective_labels.push_back(o.Label(show_conditions));
    out.objective_outputs.push_back(o.output);
  }
  for (std::size_t i = 0; i < out.set.members.size(); ++i) {
    ParetoMember member;
    member.row = out.set.members[i];
    member.evaluation_id = h.first_evaluation[static_cast<std::size_t>(member.row)];
    member.crowding = out.set.crowding[i];
    member.contribution = out.set.contributions[static_cast<Eigen::Index>(i)];
    out.members.push_back(member);
  }
  out.designs = h.designs;
  out.objectives = h.history.objectives;
  return out;
}

}  // namespace

ParetoOutcome AnalyzeStudyPareto(const std::string& db_path, const ParetoRequest& request) {
  store::Connection db = OpenStore(db_path, StoreAccess::kRead);
  return AnalyzePareto(db, request);
}

ParetoOutcome ComputeParetoSet(const std::string& db_path, const ParetoRequest& request) {
  store::Connection db = OpenStore(db_path, StoreAccess::kWrite);
  ParetoOutcome out = AnalyzePareto(db, request);
  const int m = static_cast<int>(out.objective_labels.size());
  const nlohmann::json objective_names = out.objective_labels;
  std::vector<store::ParetoMemberRecord> records;
  for (const ParetoMember& member : out.members) {
    store::ParetoMemberRecord record;
    record.evaluation_id = member.evaluation_id;
    record.crowding = member.crowding;
    record.contribution = member.contribution;
    records.push_back(record);
  }
  const nlohmann::json reference_json(
      std::vector<double>(out.reference.data(), out.reference.data() + m));
  out.pareto_set_id = store::RecordParetoSet(db, out.study.id, objective_names.dump(),
                                             "evaluations", reference_json.dump(),
                                             out.reference_rule, out.set.hypervolume, records);
  return out;
}

}  // namespace rotorstudy::app
