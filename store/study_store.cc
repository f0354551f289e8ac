// Study, point, sample and enqueue repositories; see study_store.h.
#include "store/study_store.h"

#include <fmt/format.h>

#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "engine/core/errors.h"
#include "engine/core/sha256.h"
#include "store/fault_injection.h"
#include "store/sql_util.h"
#include "store/views.h"

namespace rotorstudy::store {

const char* ToString(EvalStatus status) {
  switch (status) {
    case EvalStatus::kQueued:
      return "queued";
    case EvalStatus::kRunning:
      return "running";
    case EvalStatus::kDone:
      return "done";
    case EvalStatus::kFailed:
      return "failed";
    case EvalStatus::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

const char* ToString(SampleKind kind) {
  switch (kind) {
    case SampleKind::kOlhEse:
      return "olh-ese";
    case SampleKind::kOlhEseAugment:
      return "olh-ese-augment";
  }
  return "olh-ese";
}

SampleKind ParseSampleKind(const std::string& text) {
  if (text == ToString(SampleKind::kOlhEse)) return SampleKind::kOlhEse;
  if (text == ToString(SampleKind::kOlhEseAugment)) return SampleKind::kOlhEseAugment;
  throw StoreError(fmt::format("sample.generator '{}' is not olh-ese or olh-ese-augment", text));
}

EvalStatus ParseEvalStatus(const std::string& text) {
  for (const EvalStatus status : {EvalStatus::kQueued, EvalStatus::kRunning, EvalStatus::kDone,
                                  EvalStatus::kFailed, EvalStatus::kCancelled}) {
    if (text == ToString(status)) return status;
  }
  throw StoreError(
      fmt::format("evaluation status '{}' is not queued, running, done, failed or "
                  "cancelled",
                  text));
}

std::vector<std::string> StudyRecord::Objectives() const {
  std::vector<std::string> out;
  for (const auto& o : outputs) {
    if (o.role == "objective") out.push_back(o.spec.name);
  }
  return out;
}

std::vector<std::string> StudyRecord::Constraints() const {
  std::vector<std::string> out;
  for (const auto& o : outputs) {
    if (o.role == "constraint") out.push_back(o.spec.name);
  }
  return out;
}

void CheckStudyNameFree(Connection& connection, const std::string& name,
                        std::int64_t except_study_id) {
  Statement existing = connection.Prepare("SELECT name FROM study WHERE study_id <> ?");
  existing.Bind(1, except_study_id);
  while (existing.Step()) {
    const std::string other = existing.Text(0);
    if (other == name) throw InputError(fmt::format("study '{}' already exists", name));
    if (FoldCase(StudySlug(other)) == FoldCase(StudySlug(name))) {
      throw InputError(fmt::format(
          "study name '{}' would share the views of study '{}' (view names ignore case, and "
          "'.' and '-' become '_')",
          name, other));
    }
  }
}

// Names become view columns (variables, outputs) and view names (studies), which SQLite compares
// without regard to case: two names that fold to one are refused, naming both.
static void ValidateDefinition(Connection& connection, const StudyDefinition& d) {
  std::map<std::string, std::string> reserved;  // folded -> as spelled
  for (const auto& name : ReservedColumnNames()) reserved.emplace(FoldCase(name), name);
  std::map<std::string, std::string> columns;  // folded -> "design variable 'X'" / "output 'Y'"
  auto add_column = [&](const char* what, const std::string& name) {
    const std::string folded = FoldCase(name);
    const std::string label = fmt::format("{} '{}'", what, name);
    if (const auto r = reserved.find(folded); r != reserved.end()) {
      throw SpecError(
          fmt::format("{} uses the reserved column name '{}' (SQLite ignores case in column names)",
                      label, r->second));
    }
    const auto [it, inserted] = columns.emplace(folded, label);
    if (!inserted) {
      throw SpecError(
          fmt::format("{} and {} would be the same column (SQLite ignores case in column names)",
                      it->second, label));
    }
  };
  for (const auto& v : d.space.variables()) add_column("design variable", v.name);
  for (const auto& o : d.outputs) add_column("output", o.spec.name);
  if (d.conditions.empty()) throw SpecError("a study needs at least one condition");
  CheckStudyNameFree(connection, d.name);
  StudyViewShape shape;
  shape.name = d.name;
  for (const auto& v : d.space.variables()) shape.variables.push_back(v.name);
  for (const auto& o : d.outputs) {
    shape.outputs.push_back(o.spec.name);
    shape.objectives += o.role == "objective";
    shape.constraints += o.role == "constraint";
  }
  shape.conditions = d.conditions.size();
  CheckViewCapacity(connection, shape);
}

std::int64_t CreateStudy(Connection& connection, const StudyDefinition& d) {
  std::int64_t study_id = 0;
  WithRetry([&] {
    FaultScope scope("create-study");
    Transaction tx(connection);
    ValidateDefinition(connection, d);
    Statement insert = connection.Prepare(fmt::format(
        "INSERT INTO study (name, kind, description, seed, spec_text, spec_path, spec_dir, "
        "spec_sha256, evaluator_identity, fidelity, max_attempts, created_at) VALUES "
        "(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, {}) RETURNING study_id",
        kNowSql));
    insert.Bind(1, d.name).Bind(2, d.kind).Bind(3, d.description).Bind(4, SeedToSql(d.seed));
    insert.Bind(5, d.spec_text).Bind(6, d.spec_path).Bind(7, d.spec_dir);
    insert.Bind(8, Sha256Hex(d.spec_text)).Bind(9, d.evaluator_identity).Bind(10, d.fidelity);
    insert.Bind(11, d.max_attempts);
    insert.Step();
    study_id = insert.Int(0);
    insert.Run();

    Statement variable = connection.Prepare(
        "INSERT INTO design_variable (study_id, position, name, lower_bound, upper_bound, units, "
        "description) VALUES (?, ?, ?, ?, ?, ?, ?)");
    const auto& variables = d.space.variables();
    for (std::size_t i = 0; i < variables.size(); ++i) {
      const auto& v = variables[i];
      variable.Reset();
      variable.Bind(1, study_id).Bind(2, static_cast<std::int64_t>(i)).Bind(3, v.name);
      variable.Bind(4, v.lower).Bind(5, v.upper).Bind(6, v.units).Bind(7, v.description);
      variable.Run();
    }
    Statement output = connection.Prepare(
        "INSERT INTO study_output (study_id, position, name, units, description, role) VALUES "
        "(?, ?, ?, ?, ?, ?)");
    for (std::size_t i = 0; i < d.outputs.size(); ++i) {
      const auto& o = d.outputs[i];
      output.Reset();
      output.Bind(1, study_id).Bind(2, static_cast<std::int64_t>(i)).Bind(3, o.spec.name);
      output.Bind(4, o.spec.units).Bind(5, o.spec.description).Bind(6, o.role);
      output.Run();
    }
    Statement condition = connection.Prepare(
        "INSERT INTO condition (study_id, position, name, canonical) VALUES (?, ?, ?, ?) "
        "RETURNING condition_id");
    Statement parameter = connection.Prepare(
        "INSERT INTO condition_parameter (condition_id, name, value) VALUES (?, ?, ?)");
    for (std::size_t i = 0; i < d.conditions.size(); ++i) {
      const auto& c = d.conditions[i];
      condition.Reset();
      condition.Bind(1, study_id).Bind(2, static_cast<std::int64_t>(i)).Bind(3, c.name);
      condition.Bind(4, c.Canonical());
      condition.Step();
      const std::int64_t condition_id = condition.Int(0);
      condition.Run();
      for (const auto& [name, value] : c.parameters) {
        parameter.Reset();
        parameter.Bind(1, condition_id).Bind(2, name).Bind(3, value);
        parameter.Run();
      }
    }
    CreateStudyViews(connection, study_id);
    tx.Commit();
  });
  return study_id;
}

static StudyRecord LoadStudyWhere(Connection& connection, const char* where,
                                  const std::function<void(Statement&)>& bind) {
  Statement s = connection.Prepare(
      fmt::format("SELECT study_id, name, kind, description, seed, spec_text, spec_path, spec_dir, "
                  "evaluator_identity, fidelity, max_attempts, created_at FROM study WHERE {}",
                  where));
  bind(s);
  if (!s.Step()) throw NotFoundError("study not found");
  StudyRecord r;
  r.id = s.Int(0);
  r.name = s.Text(1);
  r.kind = s.Text(2);
  r.description = s.Text(3);
  r.seed = SeedFromSql(s.Int(4));
  r.spec_text = s.Text(5);
  r.spec_path = s.Text(6);
  r.spec_dir = s.Text(7);
  r.evaluator_identity = s.Text(8);
  r.fidelity = s.Text(9);
  r.max_attempts = static_cast<int>(s.Int(10));
  r.created_at = s.Double(11);

  std::vector<DesignVariable> variables;
  Statement v = connection.Prepare(
      "SELECT name, lower_bound, upper_bound, units, description FROM design_variable WHERE "
      "study_id = ? ORDER BY position");
  v.Bind(1, r.id);
  while (v.Step()) variables.push_back({v.Text(0), v.Double(1), v.Double(2), v.Text(3), v.Text(4)});
  r.space = DesignSpace(std::move(variables));

  Statement o = connection.Prepare(
      "SELECT name, units, description, role FROM study_output WHERE study_id = ? ORDER BY "
      "position");
  o.Bind(1, r.id);
  while (o.Step()) r.outputs.push_back({{o.Text(0), o.Text(1), o.Text(2)}, o.Text(3)});

  Statement c = connection.Prepare(
      "SELECT condition_id, name FROM condition WHERE study_id = ? ORDER BY position");
  c.Bind(1, r.id);
  Statement p = connection.Prepare(
      "SELECT name, value FROM condition_parameter WHERE condition_id = ? ORDER BY name");
  while (c.Step()) {
    ConditionRecord record;
    record.id = c.Int(0);
    record.condition.name = c.Text(1);
    p.Reset();
    p.Bind(1, record.id);
    while (p.Step()) record.condition.parameters[p.Text(0)] = p.Double(1);
    r.conditions.push_back(record);
  }
  return r;
}

StudyRecord LoadStudy(Connection& connection, const std::string& name) {
  try {
    return LoadStudyWhere(connection, "name = ?", [&](Statement& s) { s.Bind(1, name); });
  } catch (const NotFoundError&) {
    std::vector<std::string> names;
    Statement all = connection.Prepare("SELECT name FROM study ORDER BY name");
    while (all.Step()) names.push_back(all.Text(0));
    const std::string suggestion = ClosestMatch(name, names);
    if (!suggestion.empty()) {
      throw NotFoundError(
          fmt::format("study '{}' not found; did you mean '{}'?", name, suggestion));
    }
    throw NotFoundError(
        fmt::format("study '{}' not found ({} studies in {}; `rotorstudy study "
                    "list` shows them)",
                    name, names.size(), connection.path()));
  }
}

StudyRecord LoadStudyById(Connection& connection, std::int64_t study_id) {
  return LoadStudyWhere(connection, "study_id = ?", [&](Statement& s) { s.Bind(1, study_id); });
}

std::vector<StudyProgress> ListStudies(Connection& connection) {
  std::vector<StudyProgress> out;
  Statement s = connection.Prepare(
      "SELECT study, kind, total, queued, running, done, failed, cancelled FROM v_study_progress "
      "ORDER BY study");
  while (s.Step()) {
    out.push_back(
        {s.Text(0), s.Text(1), s.Int(2), s.Int(3), s.Int(4), s.Int(5), s.Int(6), s.Int(7)});
  }
  return out;
}

std::string PointIdentityFromCanonical(const std::string& evaluator_identity,
                                       const std::string& condition_canonical,
                                       const std::string& fidelity, const DesignVector& x) {
  std::string text =
      evaluator_identity + "\n" + condition_canonical + "\nfidelity:" + fidelity + "\n";
  for (std::size_t i = 0; i < x.size(); ++i) text += (i ? "," : "") + FormatExact(x[i]);
  return Sha256Hex(text);
}

std::string PointIdentity(const std::string& evaluator_identity, const Condition& condition,
                          const std::string& fidelity, const DesignVector& x) {
  return PointIdentityFromCanonical(evaluator_identity, condition.Canonical(), fidelity, x);
}

DesignVector LoadPoint(Connection& connection, std::int64_t point_id) {
  Statement s =
      connection.Cached("SELECT value FROM point_value WHERE point_id = ? ORDER BY position");
  s.Bind(1, point_id);
  std::vector<double> values;
  while (s.Step()) values.push_back(s.Double(0));
  return DesignVector(std::move(values));
}

std::int64_t UpsertPointByParts(Connection& connection, const std::string& evaluator_identity,
                                const std::string& condition_canonical, const std::string& fidelity,
                                const DesignVector& x) {
  Statement insert_point = connection.Cached(fmt::format(
      "INSERT INTO design_point (identity, evaluator_identity, condition_text, fidelity_text, "
      "dimension, created_at) VALUES (?, ?, ?, ?, ?, {}) ON CONFLICT (identity) DO NOTHING "
      "RETURNING point_id",
      kNowSql));
  const std::string identity =
      PointIdentityFromCanonical(evaluator_identity, condition_canonical, fidelity, x);
  insert_point.Bind(1, identity).Bind(2, evaluator_identity);
  insert_point.Bind(3, condition_canonical).Bind(4, fidelity);
  insert_point.Bind(5, static_cast<std::int64_t>(x.size()));
  if (insert_point.Step()) {
    const std::int64_t point_id = insert_point.Int(0);
    insert_point.Run();
    Statement insert_value =
        connection.Cached("INSERT INTO point_value (point_id, position, value) VALUES (?, ?, ?)");
    for (std::size_t i = 0; i < x.size(); ++i) {
      insert_value.Reset();
      insert_value.Bind(1, point_id).Bind(2, static_cast<std::int64_t>(i)).Bind(3, x[i]);
      insert_value.Run();
    }
    return point_id;
  }
  Statement find_point = connection.Cached("SELECT point_id FROM design_point WHERE identity = ?");
  find_point.Bind(1, identity);
  find_point.Step();
  return find_point.Int(0);
}

std::int64_t UpsertPoint(Connection& connection, const StudyRecord& study,
                         const Condition& condition, const DesignVector& x) {
  return UpsertPointByParts(connection, study.evaluator_identity, condition.Canonical(),
                            study.fidelity, x);
}

std::vector<EnqueueOutcome> EnqueueInTransaction(Connection& connection, const StudyRecord& study,
                                                 const std::vector<DesignVector>& points,
                                                 const EnqueueOptions& options) {
  std::vector<EnqueueOutcome> outcomes;
  Statement find_result =
      connection.Cached("SELECT result_id FROM result WHERE point_id = ? AND status = 'ok'");
  Statement insert_evaluation = connection.Cached(fmt::format(
      "INSERT INTO evaluation (study_id, point_id, condition_id, status, priority, origin, "
      "sample_id, max_attempts, queued_at, finished_at, result_id, cached) VALUES "
      "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, {0}, CASE WHEN CAST(?9 AS BIGINT) IS NULL THEN NULL ELSE "
      "{0} END, ?9, "
      "CAST(?9 IS NOT NULL AS INTEGER)) ON CONFLICT (study_id, point_id) DO NOTHING RETURNING "
      "evaluation_id",
      kNowSql));
  Statement find_evaluation = connection.Cached(
      "SELECT evaluation_id, status, result_id IS NOT NULL AND cached <> 0 FROM evaluation WHERE "
      "study_id = ? AND point_id = ?");

  for (const DesignVector& x : points) {
    if (x.size() != study.space.dimension()) {
      throw InputError(fmt::format("point has {} values, study '{}' has {} design variables",
                                   x.size(), study.name, study.space.dimension()));
    }
    for (const ConditionRecord& condition : study.conditions) {
      EnqueueOutcome outcome;
      outcome.condition_id = condition.id;
      outcome.point_id = UpsertPoint(connection, study, condition.condition, x);
      find_result.Reset();
      find_result.Bind(1, outcome.point_id);
      std::optional<std::int64_t> result_id;
      if (find_result.Step()) result_id = find_result.Int(0);
      find_result.Reset();

      insert_evaluation.Reset();
      insert_evaluation.Bind(1, study.id).Bind(2, outcome.point_id).Bind(3, condition.id);
      insert_evaluation.Bind(4,
                             static_cast<int>(result_id ? EvalStatus::kDone : EvalStatus::kQueued));
      insert_evaluation.Bind(5, options.priority).Bind(6, options.origin);
      insert_evaluation.Bind(7, options.sample_id).Bind(8, study.max_attempts);
      insert_evaluation.Bind(9, result_id);
      if (insert_evaluation.Step()) {
        outcome.evaluation_id = insert_evaluation.Int(0);
        outcome.created = true;
        outcome.cached = result_id.has_value();
        outcome.status = result_id ? EvalStatus::kDone : EvalStatus::kQueued;
        insert_evaluation.Run();
      } else {
        find_evaluation.Reset();
        find_evaluation.Bind(1, study.id).Bind(2, outcome.point_id);
        find_evaluation.Step();
        outcome.evaluation_id = find_evaluation.Int(0);
        outcome.status = static_cast<EvalStatus>(find_evaluation.Int(1));
        outcome.cached = find_evaluation.Int(2) != 0;
        find_evaluation.Reset();
      }
      outcomes.push_back(outcome);
    }
  }
  return outcomes;
}

std::vector<EnqueueOutcome> Enqueue(Connection& connection, const StudyRecord& study,
                                    const std::vector<DesignVector>& points,
                                    const EnqueueOptions& options) {
  std::vector<EnqueueOutcome> outcomes;
  WithRetry([&] {
    FaultScope scope("enqueue");
    Transaction tx(connection);
    outcomes = EnqueueInTransaction(connection, study, points, options);
    tx.Commit();
  });
  return outcomes;
}

int NextSampleOrdinal(Connection& connection, std::int64_t study_id) {
  Statement s =
      connection.Prepare("SELECT coalesce(max(ordinal) + 1, 0) FROM sample WHERE study_id = ?");
  s.Bind(1, study_id);
  s.Step();
  return static_cast<int>(s.Int(0));
}

std::pair<SampleRecord, std::vector<EnqueueOutcome>> RecordSampleAndEnqueue(
    Connection& connection, const StudyRecord& study, int ordinal, const NewSample& sample,
    int priority) {
  SampleRecord record;
  std::vector<EnqueueOutcome> outcomes;
  WithRetry([&] {
    FaultScope scope("sample");
    Transaction tx(connection);
    if (NextSampleOrdinal(connection, study.id) != ordinal) {
      throw InputError(fmt::format(
          "study '{}' got another sample while this one was generated; run the command again",
          study.name));
    }
    Statement insert = connection.Prepare(fmt::format(
        "INSERT INTO sample (study_id, ordinal, generator, seed, size, settings, phi_p, "
        "min_distance, created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, {}) RETURNING sample_id",
        kNowSql));
    insert.Bind(1, study.id)
        .Bind(2, ordinal)
        .Bind(3, ToString(sample.generator))
        .Bind(4, SeedToSql(sample.seed));
    insert.Bind(5, static_cast<std::int64_t>(sample.points.size())).Bind(6, sample.settings_json);
    insert.Bind(7, sample.phi_p).Bind(8, sample.min_distance);
    insert.Step();
    record.id = insert.Int(0);
    insert.Run();
    record.ordinal = ordinal;
    record.generator = sample.generator;
    record.seed = sample.seed;
    record.size = static_cast<int>(sample.points.size());
    record.phi_p = sample.phi_p;
    record.min_distance = sample.min_distance;

    EnqueueOptions options;
    options.origin = "sample";
    options.sample_id = record.id;
    options.priority = priority;
    outcomes = EnqueueInTransaction(connection, study, sample.points, options);
    // The sample lists its points once (the first condition's point ids carry the vector).
    Statement member = connection.Prepare(
        "INSERT INTO sample_point (sample_id, position, point_id) VALUES (?, ?, ?)");
    const std::size_t per_point = study.conditions.size();
    for (std::size_t i = 0; i < sample.points.size(); ++i) {
      member.Reset();
      member.Bind(1, record.id).Bind(2, static_cast<std::int64_t>(i));
      member.Bind(3, outcomes[i * per_point].point_id);
      member.Run();
    }
    tx.Commit();
  });
  return {record, outcomes};
}

std::vector<SampleRecord> ListSamples(Connection& connection, std::int64_t study_id) {
  std::vector<SampleRecord> out;
  Statement s = connection.Prepare(
      "SELECT sample_id, ordinal, generator, seed, size, phi_p, min_distance FROM sample WHERE "
      "study_id = ? ORDER BY ordinal");
  s.Bind(1, study_id);
  while (s.Step()) {
    out.push_back({s.Int(0), static_cast<int>(s.Int(1)), ParseSampleKind(s.Text(2)),
                   SeedFromSql(s.Int(3)), static_cast<int>(s.Int(4)), s.OptionalDouble(5),
                   s.OptionalDouble(6)});
  }
  return out;
}

std::vector<DesignVector> SampledPoints(Connection& connection, std::int64_t study_id) {
  std::vector<DesignVector> out;
  Statement s = connection.Prepare(
      "SELECT sp.point_id FROM sample_point sp JOIN sample s ON s.sample_id = sp.sample_id WHERE "
      "s.study_id = ? ORDER BY s.ordinal, sp.position");
  s.Bind(1, study_id);
  std::vector<std::int64_t> ids;
  while (s.Step()) ids.push_back(s.Int(0));
  for (std::int64_t id : ids) out.push_back(LoadPoint(connection, id));
  return out;
}

std::vector<DesignVector> StudyDesigns(Connection& connection, std::int64_t study_id) {
  Statement s = connection.Prepare(
      "SELECT point_id FROM evaluation WHERE study_id = ? ORDER BY evaluation_id");
  s.Bind(1, study_id);
  std::vector<std::int64_t> ids;
  while (s.Step()) ids.push_back(s.Int(0));
  std::vector<DesignVector> out;
  std::set<std::string> seen;
  for (std::int64_t id : ids) {
    DesignVector x = LoadPoint(connection, id);
    std::string key;
    for (double v : x.values()) key += FormatExact(v) + ",";
    if (seen.insert(key).second) out.push_back(std::move(x));
  }
  return out;
}

}  // namespace rotorstudy::store
