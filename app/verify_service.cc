// The `verify` use case; see verify_service.h.
#include "app/verify_service.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <numeric>

#include "app/open_store.h"
#include "app/study_support.h"
#include "app/worker_loop.h"
#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/sbo/pareto/pareto.h"
#include "store/evaluation_lookup.h"
#include "store/fit_store.h"
#include "store/study_store.h"

namespace rotorstudy::app {
namespace {

constexpr int kMaxBest = 10000;

// One output at one condition.
struct Column {
  std::string output;
  std::int64_t condition_id = 0;
  std::string label;
};

// What a study holds of each design: its values per column, whether it is feasible, and what
// became of its evaluations.
struct DesignRow {
  DesignVector x;
  std::int64_t first_evaluation = 0;
  std::vector<std::optional<double>> objectives;
  std::vector<std::optional<double>> constraints;
  int evaluations = 0, ok = 0, pending = 0;
  std::string failure;  // the first failed evaluation's reason
};

using Table = std::map<std::vector<double>, DesignRow>;

std::vector<Column> Columns(const store::StudyRecord& study, const std::vector<std::string>& names,
                            bool label_conditions) {
  std::vector<Column> columns;
  for (const auto& name : names) {
    for (const auto& c : study.conditions) {
      columns.push_back({name, c.id, label_conditions ? name + "@" + c.condition.name : name});
    }
  }
  return columns;
}

Table Collect(store::Connection& db, const store::StudyRecord& study,
              const std::vector<Column>& objectives, const std::vector<Column>& constraints) {
  Table table;
  const std::int64_t first_condition = study.conditions.front().id;
  for (const store::EvaluationState& e : store::LoadEvaluationStates(db, study.id)) {
    DesignRow& row = table[e.x.values()];
    if (row.evaluations == 0) {
      row.x = e.x;
      row.objectives.assign(objectives.size(), std::nullopt);
      row.constraints.assign(constraints.size(), std::nullopt);
    }
    ++row.evaluations;
    if (e.condition_id == first_condition && row.first_evaluation == 0) {
      row.first_evaluation = e.evaluation_id;
    }
    if (e.status == store::EvalStatus::kQueued || e.status == store::EvalStatus::kRunning) {
      ++row.pending;
    } else if (e.status == store::EvalStatus::kDone && e.result == Outcome::kOk) {
      ++row.ok;
    } else if (row.failure.empty()) {
      row.failure = e.reason.empty() ? ToString(e.status) : e.reason;
    }
  }
  auto fill = [&](const std::vector<Column>& columns, auto member) {
    for (std::size_t j = 0; j < columns.size(); ++j) {
      const store::ResponseData data =
          store::LoadResponseData(db, study, columns[j].output, columns[j].condition_id);
      for (const store::ResponseRow& r : data.rows) {
        auto it = table.find(r.x.values());
        if (it != table.end()) (it->second.*member)[j] = r.value;
      }
    }
  };
  fill(objectives, &DesignRow::objectives);
  fill(constraints, &DesignRow::constraints);
  return table;
}

bool Complete(const DesignRow& row) {
  if (row.pending > 0 || row.ok != row.evaluations) return false;
  for (const auto& v : row.objectives) {
    if (!v) return false;
  }
  for (const auto& v : row.constraints) {
    if (!v) return false;
  }
  return true;
}

bool Feasible(const DesignRow& row) {
  if (!Complete(row)) return false;
  for (const auto& v : row.constraints) {
    if (!(*v <= 0.0)) return false;
  }
  return true;
}

// Ranks of `rows` (1 best; 0 for rows that are not complete and feasible): by value for one
// column, by Pareto rank and then the first column for several.
std::vector<int> Rank(const std::vector<const DesignRow*>& rows, std::size_t columns) {
  std::vector<int> ranks(rows.size(), 0);
  std::vector<std::size_t> usable;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (Feasible(*rows[i])) usable.push_back(i);
  }
  if (usable.empty()) return ranks;
  std::vector<int> front(rows.size(), 1);
  if (columns > 1) {
    Eigen::MatrixXd f(static_cast<Eigen::Index>(usable.size()), static_cast<Eigen::Index>(columns));
    for (std::size_t r = 0; r < usable.size(); ++r) {
      for (std::size_t j = 0; j < columns; ++j) {
        f(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(j)) =
            *rows[usable[r]]->objectives[j];
      }
    }
    const std::vector<int> pareto = sbo::ParetoRanks(f);
    for (std::size_t r = 0; r < usable.size(); ++r) front[usable[r]] = pareto[r];
  }
  std::stable_sort(usable.begin(), usable.end(), [&](std::size_t a, std::size_t b) {
    if (front[a] != front[b]) return front[a] < front[b];
    return *rows[a]->objectives[0] < *rows[b]->objectives[0];
  });
  for (std::size_t r = 0; r < usable.size(); ++r) ranks[usable[r]] = static_cast<int>(r) + 1;
  return ranks;
}

VerifyValues ValuesOf(const DesignRow* row) {
  VerifyValues v;
  if (row == nullptr || row->evaluations == 0) {
    v.status = "";
    return v;
  }
  v.objectives = row->objectives;
  if (Complete(*row)) {
    v.feasible = Feasible(*row);
    v.status = "ok";
  } else if (row->pending > 0) {
    v.status = "pending";
  } else if (!row->failure.empty()) {
    v.status = "failed: " + row->failure;
  } else {
    v.status = "ok";  // evaluated, but without every output (e.g. cheap-infeasible)
  }
  return v;
}

// The companion study at `fidelity`: created from the study's stored spec, or checked to be one.
store::StudyRecord Companion(store::Connection& db, const store::StudyRecord& study,
                             const std::string& fidelity, bool& created) {
  const std::string name = study.name + "." + fidelity;
  created = false;
  try {
    store::StudyRecord existing = store::LoadStudy(db, name);
    if (existing.fidelity != fidelity || existing.spec_text != study.spec_text ||
        existing.evaluator_identity != study.evaluator_identity) {
      throw InputError(fmt::format(
          "study '{}' exists but is not the verification of '{}' at fidelity {} (another spec, "
          "evaluator or fidelity); rename or delete it",
          name, study.name, fidelity));
    }
    return existing;
  } catch (const NotFoundError&) {
  }
  problem::StudySpec spec = problem::ParseStudySpec(study.spec_text, study.name, study.spec_dir);
  spec.fidelity = fidelity;
  const problem::ResolvedStudy resolved = problem::ResolveStudy(spec);  // validates the level
  store::StudyDefinition definition = MakeStudyDefinition(spec, resolved, study.spec_path);
  definition.name = name;
  definition.description =
      fmt::format("{} at fidelity {} (rotorstudy verify)", study.name, fidelity);
  definition.spec_path = study.spec_path;
  definition.spec_dir = study.spec_dir;
  definition.evaluator_identity = study.evaluator_identity;
  store::CreateStudy(db, definition);
  created = true;
  return store::LoadStudy(db, name);
}

}  // namespace

VerifyReport RunVerify(const VerifyRequest& request) {
  if (request.best < 1 || request.best > kMaxBest) {
    throw UsageError(OptionMessage("VerifyRequest.best", OptionValue(request.best),
                                   fmt::format("must be in [1, {}]", kMaxBest)));
  }
  VerifyReport report;
  std::vector<DesignVector> designs;
  std::optional<DesignVector> baseline;
  store::StudyRecord companion;
  std::vector<Column> objectives, constraints;
  {
    store::Connection db = OpenStore(request.db_path, StoreAccess::kWrite);
    const store::StudyRecord study = store::LoadStudy(db, request.study);
    if (request.fidelity == study.fidelity) {
      throw InputError(
          fmt::format("study '{}' is evaluated at fidelity {} already; verify at "
                      "another (--fidelity)",
                      study.name, study.fidelity));
    }
    report.study = study.name;
    report.study_fidelity = study.fidelity;
    report.verify_fidelity = request.fidelity;
    const bool several = study.conditions.size() > 1;
    objectives = Columns(study, study.Objectives(), several);
    constraints = Columns(study, study.Constraints(), several);
    for (const Column& c : objectives) report.columns.push_back(c.label);
    const Table table = Collect(db, study, objectives, constraints);
    std::vector<const DesignRow*> rows;
    for (const auto& [key, row] : table) rows.push_back(&row);
    const std::vector<int> ranks = Rank(rows, objectives.size());
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (ranks[i] > 0 && ranks[i] <= request.best) order.push_back(i);
    }
    if (order.empty()) {
      throw InputError(
          fmt::format("study '{}' has no feasible design with every objective to "
                      "verify",
                      study.name));
    }
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return ranks[a] < ranks[b]; });
    for (std::size_t i : order) {
      VerifyDesign d;
      d.x = rows[i]->x;
      d.evaluation_id = rows[i]->first_evaluation;
      d.at_study = ValuesOf(rows[i]);
      d.at_study.rank = ranks[i];
      report.designs.push_back(d);
      designs.push_back(d.x);
    }
    const problem::ResolvedStudy resolved = ResolveStoredStudy(study);
    const auto named = resolved.named_designs.find("baseline");
    if (named != resolved.named_designs.end()) {
      baseline = named->second;
      VerifyDesign b;
      b.x = *baseline;
      b.baseline = true;
      const auto it = table.find(baseline->values());
      if (it != table.end()) {
        b.evaluation_id = it->second.first_evaluation;
        b.at_study = ValuesOf(&it->second);
      }
      report.baseline = b;
      if (std::find(designs.begin(), designs.end(), *baseline) == designs.end()) {
        designs.push_back(*baseline);
      }
    }
    companion = Companion(db, study, request.fidelity, report.created_companion);
    store::EnqueueOptions options;
    options.origin = "verify";
    for (const store::EnqueueOutcome& o : store::Enqueue(db, companion, designs, options)) {
      if (o.created) ++report.enqueued;
      if (o.created && o.cached) ++report.reused;
    }
  }
  report.companion = companion.name;
  if (request.jobs > 0) {
    WorkerOptions worker;
    worker.db_path = request.db_path;
    worker.study = companion.name;
    worker.jobs = request.jobs;
    worker.until_idle = true;
    worker.quiet = request.quiet;
    RunWorker(worker);
  }
  store::Connection db = OpenStore(request.db_path, StoreAccess::kRead);
  companion = store::LoadStudy(db, companion.name);
  // The companion has the same outputs and conditions (by name, with its own condition ids).
  const bool several = companion.conditions.size() > 1;
  const Table verified = Collect(db, companion, Columns(companion, companion.Objectives(), several),
                                 Columns(companion, companion.Constraints(), several));
  std::vector<const DesignRow*> rows;
  for (const VerifyDesign& d : report.designs) {
    const auto it = verified.find(d.x.values());
    rows.push_back(it == verified.end() ? nullptr : &it->second);
  }
  std::vector<const DesignRow*> present;
  for (const DesignRow* r : rows) {
    if (r) present.push_back(r);
  }
  const std::vector<int> present_ranks = Rank(present, objectives.size());
  for (std::size_t i = 0, p = 0; i < rows.size(); ++i) {
    report.designs[i].at_verify = ValuesOf(rows[i]);
    if (rows[i]) report.designs[i].at_verify.rank = present_ranks[p++];
  }
  if (report.baseline) {
    const auto it = verified.find(report.baseline->x.values());
    report.baseline->at_verify = ValuesOf(it == verified.end() ? nullptr : &it->second);
  }
  return report;
}

}  // namespace rotorstudy::app
