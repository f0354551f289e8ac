// View generation; see views.h.
#include "store/views.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <vector>

#include "engine/core/errors.h"
#include "store/dialect.h"
#include "store/sql_util.h"

namespace rotorstudy::store {
namespace {

// Result-table columns that are provenance, never outputs.
const std::set<std::string>& ResultProvenanceColumns() {
  static const std::set<std::string> kColumns = {
      "result_id",  "point_id",           "status",   "reason", "wall_time_s", "engine_version",
      "build",      "evaluator_identity", "fidelity", "worker", "host",        "evaluation_id",
      "created_at", "detail_json"};
  return kColumns;
}

struct StudyColumns {
  Backend backend = Backend::kSqlite;
  std::int64_t study_id;
  std::string name;
  std::vector<std::string> variables;                 // in design-vector order
  std::vector<std::pair<std::string, bool>> outputs;  // name, stored as a result column
  std::vector<std::string> objectives;
  std::vector<std::string> constraints;  // margins, feasible when all <= 0
  std::vector<std::pair<std::int64_t, std::string>> conditions;
};

// Typed SQL expression of one output of the row (e aliased evaluation, r result).
std::string OutputExpression(const std::string& name, bool is_column) {
  if (is_column) return "r." + QuoteIdentifier(name);
  return fmt::format(
      "(SELECT rv.value FROM main.result_value rv WHERE rv.result_id = e.result_id AND rv.name = "
      "{})",
      QuoteLiteral(name));
}

// 1 when the result is ok and every constraint margin is <= 0, 0 when one is not, NULL when the
// evaluation has no successful result.
std::string FeasibleExpression(const StudyColumns& study) {
  // PostgreSQL has booleans, not SQLite's 0/1: the same test, cast to 0/1 (NULL stays NULL).
  const bool postgres = study.backend == Backend::kPostgres;
  std::string test = postgres ? "TRUE" : "1";
  for (const auto& constraint : study.constraints) {
    for (const auto& [name, is_column] : study.outputs) {
      if (name == constraint)
        test += fmt::format(" AND {} <= 0", OutputExpression(name, is_column));
    }
  }
  if (postgres)
    return fmt::format("CASE WHEN r.status = 'ok' THEN CAST(({}) AS INTEGER) END", test);
  return fmt::format("CASE WHEN r.status = 'ok' THEN ({}) END", test);
}

StudyColumns LoadStudyColumns(Connection& connection, std::int64_t study_id,
                              const std::set<std::string>& result_columns) {
  StudyColumns study;
  study.backend = connection.backend();
  study.study_id = study_id;
  {
    Statement s = connection.Prepare("SELECT name FROM study WHERE study_id = ?");
    s.Bind(1, study_id);
    if (!s.Step()) throw NotFoundError(fmt::format("study id {} not found", study_id));
    study.name = s.Text(0);
  }
  {
    Statement s =
        connection.Prepare("SELECT name FROM design_variable WHERE study_id = ? ORDER BY position");
    s.Bind(1, study_id);
    while (s.Step()) study.variables.push_back(s.Text(0));
  }
  {
    Statement s = connection.Prepare(
        "SELECT name, role FROM study_output WHERE study_id = ? ORDER BY position");
    s.Bind(1, study_id);
    while (s.Step()) {
      const std::string name = s.Text(0);
      study.outputs.emplace_back(name, result_columns.count(name) > 0);
      if (s.Text(1) == "objective") study.objectives.push_back(name);
      if (s.Text(1) == "constraint") study.constraints.push_back(name);
    }
  }
  {
    Statement s = connection.Prepare(
        "SELECT condition_id, name FROM condition WHERE study_id = ? ORDER BY position");
    s.Bind(1, study_id);
    while (s.Step()) study.conditions.emplace_back(s.Int(0), s.Text(1));
  }
  return study;
}

const char* kFixedColumns =
    "e.evaluation_id, st.name AS status, c.name AS condition, e.origin, e.sample_id, e.priority,\n"
    "  e.attempts, e.cached, {feasible} AS feasible, r.wall_time_s, e.worker, e.host,\n"
    "  strftime('%Y-%m-%dT%H:%M:%fZ', e.queued_at, 'unixepoch') AS queued_at,\n"
    "  strftime('%Y-%m-%dT%H:%M:%fZ', e.started_at, 'unixepoch') AS started_at,\n"
    "  strftime('%Y-%m-%dT%H:%M:%fZ', e.finished_at, 'unixepoch') AS finished_at,\n"
    "  coalesce(e.error, nullif(r.reason, '')) AS error, e.point_id, e.result_id";

std::vector<std::string> FixedColumnNames() {
  return {"evaluation_id", "status",     "condition",   "origin",      "sample_id", "priority",
          "attempts",      "cached",     "feasible",    "wall_time_s", "worker",    "host",
          "queued_at",     "started_at", "finished_at", "error",       "point_id",  "result_id"};
}

std::vector<std::string> StudyColumnNames(const StudyColumns& study) {
  std::vector<std::string> names = FixedColumnNames();
  names.insert(names.end(), study.variables.begin(), study.variables.end());
  for (const auto& [name, is_column] : study.outputs) names.push_back(name);
  return names;
}

std::string EvaluationsViewSql(const StudyColumns& study, const std::string& view_name,
                               bool temporary) {
  std::string sql = fmt::format(
      "CREATE {}VIEW {} AS\nSELECT {}", temporary ? "TEMP " : "", QuoteIdentifier(view_name),
      fmt::format(fmt::runtime(kFixedColumns), fmt::arg("feasible", FeasibleExpression(study))));
  for (std::size_t i = 0; i < study.variables.size(); ++i) {
    sql += fmt::format(
        ",\n  (SELECT pv.value FROM main.point_value pv WHERE pv.point_id = e.point_id AND "
        "pv.position = {}) AS {}",
        i, QuoteIdentifier(study.variables[i]));
  }
  for (const auto& [name, is_column] : study.outputs) {
    sql += fmt::format(",\n  {} AS {}", OutputExpression(name, is_column), QuoteIdentifier(name));
  }
  sql += fmt::format(
      "\nFROM main.evaluation e\n"
      "JOIN main.evaluation_status st ON st.code = e.status\n"
      "JOIN main.condition c ON c.condition_id = e.condition_id\n"
      "LEFT JOIN main.result r ON r.result_id = e.result_id\n"
      "WHERE e.study_id = {}",
      study.study_id);
  return sql;
}

// One arm per (objective, condition): the lean subquery finds the best evaluation id through the
// result columns (or result_value) without computing the wide row of every candidate.
// padding_null: PaddingNull (dialect.h), the `value` of a study without objectives.
std::string BestViewSql(const StudyColumns& study, const std::string& view_name,
                        const std::string& evaluations_view, bool temporary,
                        const char* padding_null) {
  std::vector<std::string> arms;
  // PostgreSQL plans on its own: a plain JOIN where SQLite's plan is fixed by CROSS JOIN and
  // INDEXED BY.
  const bool postgres = study.backend == Backend::kPostgres;
  const std::string cross = postgres ? "JOIN" : "CROSS JOIN";
  const std::string indexed = postgres ? "" : " INDEXED BY evaluation_result";
  for (const std::string& objective : study.objectives) {
    bool is_column = false;
    for (const auto& [name, column] : study.outputs) {
      if (name == objective) is_column = column;
    }
    for (const auto& [condition_id, condition_name] : study.conditions) {
      // Walk the objective's index in ascending order and stop at the first row of this study
      // (LIMIT 1): the plan is fixed (CROSS JOIN, INDEXED BY) so v_best stays fast at 10^5 rows.
      std::string best;
      if (is_column) {
        best = fmt::format(
            "SELECT e.evaluation_id FROM main.result r {4} main.evaluation e{5} "
            "ON e.result_id = r.result_id WHERE r.status = 'ok' AND r.{2} IS "
            "NOT NULL AND e.study_id = {0} AND e.condition_id = {1} AND e.status = 2 AND "
            "coalesce({3}, 0) = 1 ORDER BY r.{2}, e.evaluation_id LIMIT 1",
            study.study_id, condition_id, QuoteIdentifier(objective), FeasibleExpression(study),
            cross, indexed);
      } else {
        best = fmt::format(
            "SELECT e.evaluation_id FROM main.result_value bv {4} main.result r ON "
            "r.result_id = bv.result_id {4} main.evaluation e{5} "
            "ON e.result_id = r.result_id WHERE bv.name = {2} AND r.status = "
            "'ok' AND e.study_id = {0} AND e.condition_id = {1} AND e.status = 2 AND "
            "coalesce({3}, 0) = 1 ORDER BY bv.value, e.evaluation_id LIMIT 1",
            study.study_id, condition_id, QuoteLiteral(objective), FeasibleExpression(study), cross,
            indexed);
      }
      arms.push_back(fmt::format(
          "SELECT {0} AS objective, v.{1} AS value, v.* FROM {2} v WHERE v.evaluation_id = ({3})",
          QuoteLiteral(objective), QuoteIdentifier(objective), QuoteIdentifier(evaluations_view),
          best));
    }
  }
  if (arms.empty()) {
    // No objective declared: an empty view with the same columns.
    arms.push_back(fmt::format("SELECT NULL AS objective, {} AS value, v.* FROM {} v WHERE 1 = 0",
                               padding_null, QuoteIdentifier(evaluations_view)));
  }
  std::string sql =
      fmt::format("CREATE {}VIEW {} AS\n", temporary ? "TEMP " : "", QuoteIdentifier(view_name));
  for (std::size_t i = 0; i < arms.size(); ++i) {
    sql += (i == 0 ? "" : "\nUNION ALL\n") + arms[i];
  }
  return sql;
}

std::vector<std::int64_t> StudyIds(Connection& connection) {
  std::vector<std::int64_t> ids;
  Statement s = connection.Prepare("SELECT study_id FROM study ORDER BY study_id");
  while (s.Step()) ids.push_back(s.Int(0));
  return ids;
}

void DropGeneratedViews(Connection& connection, bool only_global) {
  // The global views first: on PostgreSQL a view cannot be dropped while another uses it.
  std::vector<std::string> names = {"v_evaluations", "v_best"};
  for (const std::string& name : ViewNames(connection)) {
    if (name.rfind("v_evaluations_", 0) == 0 || name.rfind("v_best_", 0) == 0) {
      names.push_back(name);
    }
  }
  for (const auto& name : names) {
    if (only_global && name != "v_evaluations" && name != "v_best") continue;
    connection.Exec(fmt::format("DROP VIEW IF EXISTS main.{}", QuoteIdentifier(name)));
  }
}

// The global unions: every study's rows, columns padded to the union of all studies' columns.
// Names that differ only in case are one column (as SQLite sees them), spelled as first seen.
void CreateGlobalViews(Connection& connection, const std::vector<StudyColumns>& studies) {
  std::vector<std::string> all_columns;
  std::set<std::string> seen;
  for (const auto& study : studies) {
    for (const auto& name : StudyColumnNames(study)) {
      if (seen.insert(FoldCase(name)).second) all_columns.push_back(name);
    }
  }
  auto union_sql = [&](const char* prefix, const std::vector<std::string>& leading) {
    // PostgreSQL resolves a UNION's column types pairwise, so two leading arms with a bare NULL
    // make the column text and a later arm's double precision cannot join it: there a padding
    // NULL carries the type the column has in the first study's view that holds it.
    std::map<std::string, std::string> types;  // folded column name -> SQL type
    if (connection.backend() == Backend::kPostgres) {
      for (const auto& study : studies) {
        for (const auto& [name, type] :
             ViewColumnTypes(connection, std::string(prefix) + StudySlug(study.name))) {
          types.emplace(FoldCase(name), type);
        }
      }
    }
    auto padding = [&](const std::string& column) {
      const auto type = types.find(FoldCase(column));
      if (type == types.end()) return fmt::format(", NULL AS {}", QuoteIdentifier(column));
      return fmt::format(", CAST(NULL AS {}) AS {}", type->second, QuoteIdentifier(column));
    };
    std::vector<std::string> arms;
    for (const auto& study : studies) {
      std::set<std::string> have;
      for (const auto& name : StudyColumnNames(study)) have.insert(FoldCase(name));
      std::string arm = fmt::format("SELECT {} AS study", QuoteLiteral(study.name));
      for (const auto& lead : leading) arm += ", " + lead;
      for (const auto& column : all_columns) {
        arm += have.count(FoldCase(column)) ? fmt::format(", {}", QuoteIdentifier(column))
                                            : padding(column);
      }
      arm += fmt::format(" FROM {}", QuoteIdentifier(std::string(prefix) + StudySlug(study.name)));
      arms.push_back(arm);
    }
    if (arms.empty()) {
      std::string arm = "SELECT NULL AS study";
      for (const auto& lead : leading) arm += ", NULL AS " + lead;
      for (const auto& column : FixedColumnNames()) arm += ", NULL AS " + QuoteIdentifier(column);
      arms.push_back(arm + " WHERE 1 = 0");
    }
    std::string sql;
    for (std::size_t i = 0; i < arms.size(); ++i) sql += (i == 0 ? "" : "\nUNION ALL\n") + arms[i];
    return sql;
  };
  connection.Exec("CREATE VIEW main.v_evaluations AS\n" + union_sql("v_evaluations_", {}));
  connection.Exec("CREATE VIEW main.v_best AS\n" + union_sql("v_best_", {"objective", "value"}));
}

}  // namespace

const std::set<std::string>& ReservedColumnNames() {
  static const std::set<std::string> kNames = [] {
    std::set<std::string> names;
    for (const auto& n : FixedColumnNames()) names.insert(n);
    for (const auto& n : ResultProvenanceColumns()) names.insert(n);
    names.insert({"study", "objective", "value", "rowid", "oid", "_rowid_"});
    return names;
  }();
  return kNames;
}

std::string FoldCase(const std::string& identifier) {
  std::string folded = identifier;
  for (char& c : folded) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return folded;
}

void CheckViewCapacity(Connection& connection, const StudyViewShape& study) {
  const DialectLimits limits = Limits(connection);
  const int max_columns = limits.max_columns;
  const int max_depth = limits.max_expression_depth;
  const int max_arms = limits.max_compound_select;
  if (limits.max_identifier_bytes > 0) {
    // PostgreSQL truncates longer identifiers, which would make two names one; refused on both
    // backends (docs/schema.md, "Names and identifiers").
    std::vector<std::string> identifiers = {"v_evaluations_" + StudySlug(study.name),
                                            "v_best_" + StudySlug(study.name)};
    identifiers.insert(identifiers.end(), study.variables.begin(), study.variables.end());
    identifiers.insert(identifiers.end(), study.outputs.begin(), study.outputs.end());
    for (const std::string& identifier : identifiers) {
      if (static_cast<int>(identifier.size()) > limits.max_identifier_bytes) {
        throw SpecError(fmt::format(
            "study '{}': the name '{}' is {} bytes, longer than the {} bytes a PostgreSQL "
            "identifier holds (the limit on both backends)",
            study.name, identifier, identifier.size(), limits.max_identifier_bytes));
      }
    }
  }
  const long long allowed = max_columns - kViewColumnMargin;
  const long long fixed = static_cast<long long>(FixedColumnNames().size());
  const long long own = static_cast<long long>(study.variables.size() + study.outputs.size());
  // v_best_<study>: objective, value, then every column of v_evaluations_<study>.
  if (2 + fixed + own > allowed) {
    throw SpecError(fmt::format(
        "study '{}' has {} design variables and {} outputs: its views would have {} columns, "
        "more than the {} rotorstudy allows (the smaller backend, PostgreSQL, holds {}); at most "
        "{} variables and outputs",
        study.name, study.variables.size(), study.outputs.size(), 2 + fixed + own, allowed,
        max_columns, allowed - 2 - fixed));
  }
  // The global v_best: study, objective, value, then the union of every study's columns.
  std::set<std::string> names;
  for (const auto& n : FixedColumnNames()) names.insert(FoldCase(n));
  for (const auto& n : study.variables) names.insert(FoldCase(n));
  for (const auto& n : study.outputs) names.insert(FoldCase(n));
  const long long with_new = static_cast<long long>(names.size());
  long long studies = 0;
  {
    Statement s = connection.Prepare(
        "SELECT name FROM design_variable UNION ALL SELECT name FROM study_output");
    while (s.Step()) names.insert(FoldCase(s.Text(0)));
    Statement count = connection.Prepare("SELECT count(*) FROM study");
    count.Step();
    studies = count.Int(0);
  }
  const long long global = 3 + static_cast<long long>(names.size());
  if (global > allowed) {
    throw SpecError(fmt::format(
        "study '{}' would widen the global views v_evaluations and v_best of this database to {} "
        "columns ({} names of its own, {} of the other studies), more than the {} rotorstudy "
        "allows (the smaller backend, PostgreSQL, holds {}); create it in a database of its own",
        study.name, global, with_new - fixed, static_cast<long long>(names.size()) - with_new,
        allowed, max_columns));
  }
  // FeasibleExpression chains one comparison per constraint, two expression levels each (at
  // SQLite's default depth of 1000, v_best fails from 488 constraints on).
  const long long max_constraints = (max_depth - kViewColumnMargin) / 2;
  if (static_cast<long long>(study.constraints) > max_constraints) {
    throw SpecError(fmt::format(
        "study '{}' has {} constraints; its feasibility test would be deeper than SQLite's "
        "expression depth of {} (at most {} constraints)",
        study.name, study.constraints, max_depth, max_constraints));
  }
  const std::size_t best_arms = std::max<std::size_t>(1, study.objectives * study.conditions);
  if (best_arms > static_cast<std::size_t>(max_arms)) {
    throw SpecError(fmt::format(
        "study '{}' has {} objectives at {} conditions: v_best would unite {} queries, more than "
        "SQLite's {}",
        study.name, study.objectives, study.conditions, best_arms, max_arms));
  }
  if (studies + 1 > max_arms) {
    throw SpecError(
        fmt::format("this database holds {} studies, the most its global views can unite (SQLite's "
                    "compound-select limit); create study '{}' in a database of its own",
                    studies, study.name));
  }
}

std::string StudySlug(const std::string& study_name) {
  std::string slug = study_name;
  for (char& c : slug) {
    if (c == '.' || c == '-') c = '_';
  }
  return slug;
}

std::set<std::string> ResultOutputColumns(Connection& connection) {
  std::set<std::string> columns;
  for (std::string& name : TableColumns(connection, "result")) {
    if (!ResultProvenanceColumns().count(name)) columns.insert(std::move(name));
  }
  return columns;
}

void RebuildAllViews(Connection& connection) {
  DropGeneratedViews(connection, false);
  const std::set<std::string> result_columns = ResultOutputColumns(connection);
  std::vector<StudyColumns> studies;
  for (std::int64_t id : StudyIds(connection)) {
    StudyColumns study = LoadStudyColumns(connection, id, result_columns);
    const std::string slug = StudySlug(study.name);
    connection.Exec(EvaluationsViewSql(study, "v_evaluations_" + slug, false));
    connection.Exec(BestViewSql(study, "v_best_" + slug, "v_evaluations_" + slug, false,
                                PaddingNull(connection)));
    studies.push_back(std::move(study));
  }
  CreateGlobalViews(connection, studies);
}

void CreateStudyViews(Connection& connection, std::int64_t study_id) {
  const std::set<std::string> result_columns = ResultOutputColumns(connection);
  StudyColumns study = LoadStudyColumns(connection, study_id, result_columns);
  const std::string slug = StudySlug(study.name);
  connection.Exec(EvaluationsViewSql(study, "v_evaluations_" + slug, false));
  connection.Exec(BestViewSql(study, "v_best_" + slug, "v_evaluations_" + slug, false,
                              PaddingNull(connection)));
  DropGeneratedViews(connection, true);
  std::vector<StudyColumns> studies;
  for (std::int64_t id : StudyIds(connection)) {
    studies.push_back(LoadStudyColumns(connection, id, result_columns));
  }
  CreateGlobalViews(connection, studies);
}

void CreateScopedTempViews(Connection& connection, const std::string& study_name) {
  std::int64_t study_id = 0;
  {
    Statement s = connection.Prepare("SELECT study_id FROM main.study WHERE name = ?");
    s.Bind(1, study_name);
    if (!s.Step()) throw NotFoundError(fmt::format("study '{}' not found", study_name));
    study_id = s.Int(0);
  }
  const StudyColumns study =
      LoadStudyColumns(connection, study_id, ResultOutputColumns(connection));
  connection.Exec(EvaluationsViewSql(study, "v_evaluations", true));
  connection.Exec(BestViewSql(study, "v_best", "v_evaluations", true, PaddingNull(connection)));
}

}  // namespace rotorstudy::store
