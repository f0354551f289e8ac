// Copying studies between stores; see study_copy.h.
#include "store/study_copy.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "engine/core/errors.h"
#include "store/dialect.h"
#include "store/schema.h"
#include "store/views.h"

namespace rotorstudy::store {
namespace {

// How a row of a shared table may already exist at the destination.
enum class Match { kNone, kPointIdentity, kOkResult };

struct TableSpec {
  std::string name;
  std::string id;     // the INTEGER PRIMARY KEY the destination may renumber ("" for none)
  std::string where;  // the source rows to copy
  std::vector<std::pair<std::string, std::string>> refs;  // column -> table whose ids it holds
  // Rows whose `skip_when_reused` row (a column of refs) was reused at the destination are
  // skipped: that row's own children are there already.
  std::string skip_when_reused;
  Match match = Match::kNone;
};

// Tables the copy leaves on purpose: a fixed table every schema has, and a live process's lock.
const std::vector<std::string> kLeftTables = {"evaluation_status", "ego_driver"};

constexpr std::size_t kMaxBatchRows = 200;
constexpr std::size_t kMaxBatchParameters = 30000;

std::string Quote(const std::string& identifier) { return "\"" + identifier + "\""; }

// Every table, in an order in which references point backwards, with the source rows of the
// studies `in` (a parenthesized list of study ids). The source holds the current schema
// (CopyDatabase refuses another), so the HHC rows are those of migration 0009, a result's own.
std::vector<TableSpec> Tables(const std::string& in) {
  const std::string study = "study_id IN " + in;
  const auto ids = [&](const char* id, const char* table) {
    return fmt::format("SELECT {} FROM main.{} WHERE {}", id, table, study);
  };
  const std::string conditions = ids("condition_id", "condition");
  const std::string samples = ids("sample_id", "sample");
  const std::string evaluations = ids("evaluation_id", "evaluation");
  const std::string fits = ids("fit_id", "surrogate_fit");
  const std::string pareto_sets = ids("pareto_set_id", "pareto_set");
  const std::string sensitivity_runs = ids("sensitivity_run_id", "sensitivity_run");
  const std::string optimization_runs = ids("optimization_run_id", "optimization_run");
  const std::string ego_runs = ids("ego_run_id", "ego_run");
  const std::string active_runs = ids("active_run_id", "active_run");
  const std::string results = fmt::format(
      "SELECT result_id FROM main.evaluation WHERE {} AND result_id IS NOT NULL", study);
  const std::string points = fmt::format(
      "SELECT point_id FROM main.evaluation WHERE {0} "
      "UNION SELECT point_id FROM main.sample_point WHERE sample_id IN ({1}) "
      "UNION SELECT point_id FROM main.ego_proposal WHERE ego_run_id IN ({2}) "
      "UNION SELECT point_id FROM main.optimization_candidate WHERE optimization_run_id IN ({3}) "
      "AND point_id IS NOT NULL "
      "UNION SELECT point_id FROM main.result WHERE result_id IN ({4})",
      study, samples, ego_runs, optimization_runs, results);
  const auto in_set = [](const char* column, const std::string& select) {
    return fmt::format("{} IN ({})", column, select);
  };
  const std::pair<std::string, std::string> to_study{"study_id", "study"};
  std::vector<TableSpec> tables = {
      {"study", "study_id", study, {}, "", Match::kNone},
      {"design_variable", "", study, {to_study}, "", Match::kNone},
      {"condition", "condition_id", study, {to_study}, "", Match::kNone},
      {"condition_parameter",
       "",
       in_set("condition_id", conditions),
       {{"condition_id", "condition"}},
       "",
       Match::kNone},
      {"study_output", "", study, {to_study}, "", Match::kNone},
      {"design_point", "point_id", in_set("point_id", points), {}, "", Match::kPointIdentity},
      {"point_value",
       "",
       in_set("point_id", points),
       {{"point_id", "design_point"}},
       "point_id",
       Match::kNone},
      {"sample", "sample_id", study, {to_study}, "", Match::kNone},
      {"sample_point",
       "",
       in_set("sample_id", samples),
       {{"sample_id", "sample"}, {"point_id", "design_point"}},
       "",
       Match::kNone},
      // result.evaluation_id is set after the evaluations (CopyStudies).
      {"result",
       "result_id",
       in_set("result_id", results),
       {{"point_id", "design_point"}},
       "",
       Match::kOkResult},
      {"result_value",
       "",
       in_set("result_id", results),
       {{"result_id", "result"}},
       "result_id",
       Match::kNone},
      // A result's own rows, like result_value: skipped with a result the destination had.
      {"hhc_update",
       "",
       in_set("result_id", results),
       {{"result_id", "result"}},
       "result_id",
       Match::kNone},
      {"hhc_transfer",
       "",
       in_set("result_id", results),
       {{"result_id", "result"}},
       "result_id",
       Match::kNone},
      {"evaluation",
       "evaluation_id",
       study,
       {to_study,
        {"point_id", "design_point"},
        {"condition_id", "condition"},
        {"sample_id", "sample"},
        {"result_id", "result"}},
       "",
       Match::kNone},
      {"evaluation_attempt",
       "",
       in_set("evaluation_id", evaluations),
       {{"evaluation_id", "evaluation"}},
       "",
       Match::kNone},
      {"surrogate_fit",
       "fit_id",
       study,
       {to_study,
        {"condition_id", "condition"},
        {"test_sample_id", "sample"},
        {"parent_fit_id", "surrogate_fit"}},
       "",
       Match::kNone},
      {"surrogate_fit_training",
       "",
       in_set("fit_id", fits),
       {{"fit_id", "surrogate_fit"}, {"evaluation_id", "evaluation"}},
       "",
       Match::kNone},
      {"surrogate_fit_test",
       "",
       in_set("fit_id", fits),
       {{"fit_id", "surrogate_fit"}, {"evaluation_id", "evaluation"}},
       "",
       Match::kNone},
      {"surrogate_fit_component",
       "",
       in_set("fit_id", fits),
       {{"fit_id", "surrogate_fit"}, {"component_fit_id", "surrogate_fit"}},
       "",
       Match::kNone},
      {"pareto_set", "pareto_set_id", study, {to_study}, "", Match::kNone},
      {"pareto_member",
       "",
       in_set("pareto_set_id", pareto_sets),
       {{"pareto_set_id", "pareto_set"}, {"evaluation_id", "evaluation"}},
       "",
       Match::kNone},
      {"sensitivity_run",
       "sensitivity_run_id",
       study,
       {to_study, {"fit_id", "surrogate_fit"}, {"reduced_fit_id", "surrogate_fit"}},
       "",
       Match::kNone},
      {"sensitivity_index",
       "",
       in_set("sensitivity_run_id", sensitivity_runs),
       {{"sensitivity_run_id", "sensitivity_run"}},
       "",
       Match::kNone},
      {"optimization_run", "optimization_run_id", study, {to_study}, "", Match::kNone},
      {"optimization_constraint",
       "",
       in_set("optimization_run_id", optimization_runs),
       {{"optimization_run_id", "optimization_run"}, {"fit_id", "surrogate_fit"}},
       "",
       Match::kNone},
      {"optimization_candidate",
       "",
       in_set("optimization_run_id", optimization_runs),
       {{"optimization_run_id", "optimization_run"},
        {"fit_id", "surrogate_fit"},
        {"point_id", "design_point"},
        {"evaluation_id", "evaluation"}},
       "",
       Match::kNone},
      {"optimization_prediction",
       "",
       in_set("optimization_run_id", optimization_runs),
       {{"optimization_run_id", "optimization_run"}},
       "",
       Match::kNone},
      {"optimization_distance",
       "",
       in_set("optimization_run_id", optimization_runs),
       {{"optimization_run_id", "optimization_run"}},
       "",
       Match::kNone},
      {"ego_run", "ego_run_id", study, {to_study}, "", Match::kNone},
      {"ego_iteration",
       "",
       in_set("ego_run_id", ego_runs),
       {{"ego_run_id", "ego_run"}, {"best_evaluation", "evaluation"}},
       "",
       Match::kNone},
      {"ego_proposal",
       "",
       in_set("ego_run_id", ego_runs),
       {{"ego_run_id", "ego_run"}, {"point_id", "design_point"}, {"evaluation_id", "evaluation"}},
       "",
       Match::kNone},
      // An active/passive run (0011) with the members among the copied evaluations: copying a
      // study alone leaves out its runs' members in companion studies that are not copied.
      {"active_run",
       "active_run_id",
       study + " AND parent_evaluation_id IN (" + evaluations + ")",
       {to_study, {"parent_evaluation_id", "evaluation"}},
       "",
       Match::kNone},
      {"active_run_member",
       "",
       in_set("active_run_id", active_runs) + " AND " + in_set("evaluation_id", evaluations),
       {{"active_run_id", "active_run"}, {"evaluation_id", "evaluation"}},
       "",
       Match::kNone},
  };
  return tables;
}

// One column value as read.
struct Value {
  ColumnKind kind = ColumnKind::kNull;
  std::int64_t integer = 0;
  double real = 0.0;
  std::string text;
};

Value Read(Statement& s, int column) {
  Value v;
  v.kind = s.Kind(column);
  switch (v.kind) {
    case ColumnKind::kNull:
      break;
    case ColumnKind::kInteger:
      v.integer = s.Int(column);
      break;
    case ColumnKind::kReal:
      v.real = s.Double(column);
      break;
    case ColumnKind::kText:
    case ColumnKind::kBlob:
      v.text = s.Text(column);
      break;
  }
  return v;
}

void BindValue(Statement& s, int index, const Value& v) {
  switch (v.kind) {
    case ColumnKind::kNull:
      s.BindNull(index);
      break;
    case ColumnKind::kInteger:
      s.Bind(index, v.integer);
      break;
    case ColumnKind::kReal:
      s.Bind(index, v.real);
      break;
    case ColumnKind::kText:
    case ColumnKind::kBlob:
      s.Bind(index, v.text);
      break;
  }
}

std::int64_t MaxId(Connection& db, const std::string& table, const std::string& id) {
  Statement s =
      db.Prepare(fmt::format("SELECT coalesce(max({}), 0) FROM main.{}", Quote(id), Quote(table)));
  return s.Step() ? s.Int(0) : 0;
}

// The copy of one call: the id maps of every table and what was reused.
class Copier {
 public:
  Copier(Connection& source, Connection& destination, CopySummary& summary)
      : source_(source), destination_(destination), summary_(summary) {}

  void CopyTable(const TableSpec& table) {
    const std::vector<std::string> columns = TableColumns(source_, table.name);
    std::vector<std::string> target = TableColumns(destination_, table.name);
    std::vector<std::string> sorted_source = columns;
    std::sort(sorted_source.begin(), sorted_source.end());
    std::sort(target.begin(), target.end());
    if (sorted_source != target) {
      throw InputError(
          fmt::format("db copy: table {} has other columns at the destination; nothing was copied",
                      table.name));
    }
    const auto index_of = [&](const std::string& name) {
      const auto it = std::find(columns.begin(), columns.end(), name);
      if (it == columns.end()) {
        throw InputError(fmt::format("db copy: table {} has no column {}", table.name, name));
      }
      return static_cast<int>(it - columns.begin());
    };
    std::vector<std::pair<int, std::string>> refs;
    for (const auto& [column, to] : table.refs) refs.emplace_back(index_of(column), to);
    const int id = table.id.empty() ? -1 : index_of(table.id);
    const int skip = table.skip_when_reused.empty() ? -1 : index_of(table.skip_when_reused);

    std::string list;
    for (std::size_t i = 0; i < columns.size(); ++i) list += (i ? ", " : "") + Quote(columns[i]);
    Statement read = source_.Prepare(
        fmt::format("SELECT {} FROM main.{} WHERE {}{}", list, Quote(table.name), table.where,
                    id >= 0 ? " ORDER BY " + Quote(table.id) : std::string()));
    // Rows go in multi-row INSERTs (one round trip per batch on PostgreSQL), within both
    // backends' limits on bound parameters (SQLite 32766, PostgreSQL 65535).
    const std::size_t batch = std::max<std::size_t>(
        1, std::min<std::size_t>(kMaxBatchRows, kMaxBatchParameters / columns.size()));
    std::vector<std::vector<Value>> pending;
    std::optional<Statement> full_batch;
    const auto flush = [&] {
      if (pending.empty()) return;
      const auto sql = [&](std::size_t rows) {
        std::string values;
        for (std::size_t r = 0; r < rows; ++r) {
          values += r ? ", (" : "(";
          for (std::size_t c = 0; c < columns.size(); ++c) {
            values += fmt::format("{}?{}", c ? ", " : "", r * columns.size() + c + 1);
          }
          values += ")";
        }
        return fmt::format("INSERT INTO main.{} ({}) VALUES {}", Quote(table.name), list, values);
      };
      std::optional<Statement> partial;
      Statement* insert = nullptr;
      if (pending.size() == batch) {
        if (!full_batch) full_batch.emplace(destination_.Prepare(sql(batch)));
        insert = &*full_batch;
        insert->Reset();
      } else {
        partial.emplace(destination_.Prepare(sql(pending.size())));
        insert = &*partial;
      }
      int index = 1;
      for (const std::vector<Value>& row : pending) {
        for (const Value& value : row) BindValue(*insert, index++, value);
      }
      insert->Run();
      pending.clear();
    };

    std::unordered_set<std::int64_t> taken;
    std::int64_t next = 0;
    if (id >= 0) {
      Statement existing = destination_.Prepare(
          fmt::format("SELECT {} FROM main.{}", Quote(table.id), Quote(table.name)));
      while (existing.Step()) taken.insert(existing.Int(0));
      next = std::max(MaxId(destination_, table.name, table.id),
                      MaxId(source_, table.name, table.id)) +
             1;
    }
    std::unordered_map<std::int64_t, std::int64_t>& map = maps_[table.name];
    std::int64_t inserted = 0;
    while (read.Step()) {
      std::vector<Value> row;
      row.reserve(columns.size());
      for (int c = 0; c < static_cast<int>(columns.size()); ++c) row.push_back(Read(read, c));
      if (skip >= 0) {
        const std::string& parent = table.refs[0].second;
        if (reused_[parent].count(row[skip].integer)) continue;
      }
      for (const auto& [column, to] : refs) Remap(table.name, columns[column], to, row[column]);
      if (id >= 0) {
        const std::int64_t old_id = row[id].integer;
        if (const std::optional<std::int64_t> existing =
                taken.empty() ? std::nullopt : Existing(table, columns, row)) {
          map[old_id] = *existing;
          reused_[table.name].insert(old_id);
          reused_targets_[table.name].insert(*existing);
          continue;
        }
        std::int64_t new_id = old_id;
        if (taken.count(old_id)) {
          new_id = next++;
          ++summary_.renumbered;
        }
        taken.insert(new_id);
        map[old_id] = new_id;
        row[id].integer = new_id;
        if (table.name == "result") {
          const Value& evaluation = row[index_of("evaluation_id")];
          if (evaluation.kind == ColumnKind::kInteger) {
            result_evaluations_.emplace_back(new_id, evaluation.integer);
          }
        }
      }
      pending.push_back(std::move(row));
      if (pending.size() == batch) flush();
      ++inserted;
    }
    flush();
    if (id >= 0) FollowExplicitIds(destination_, table.name, table.id);
    summary_.rows[table.name] = inserted;
  }

  // result.evaluation_id names the evaluation that computed the result: renumbered with the
  // evaluations, NULL when that evaluation (another study's) was not copied.
  void FixResultEvaluations() {
    const auto& evaluations = maps_["evaluation"];
    Statement update =
        destination_.Prepare("UPDATE main.result SET evaluation_id = ? WHERE result_id = ?");
    for (const auto& [result, evaluation] : result_evaluations_) {
      const auto it = evaluations.find(evaluation);
      if (it != evaluations.end() && it->second == evaluation) continue;
      update.Reset();
      update.Bind(1, it == evaluations.end() ? std::optional<std::int64_t>()
                                             : std::optional<std::int64_t>(it->second));
      update.Bind(2, result);
      update.Run();
    }
  }

  std::int64_t Mapped(const std::string& table, std::int64_t old_id) {
    return maps_[table].at(old_id);
  }

 private:
  void Remap(const std::string& table, const std::string& column, const std::string& to,
             Value& value) {
    if (value.kind == ColumnKind::kNull) return;
    const auto& map = maps_[to];
    const auto it = map.find(value.integer);
    if (value.kind != ColumnKind::kInteger || it == map.end()) {
      throw InputError(fmt::format(
          "db copy: {}.{} = {} names a row of {} that is not part of the copy; nothing was copied",
          table, column,
          value.kind == ColumnKind::kInteger ? std::to_string(value.integer) : value.text, to));
    }
    value.integer = it->second;
  }

  // The destination's row this one is (shared rows only): the point with the same identity, the
  // ok result of the same (already mapped) point. Asked only when the destination's table has
  // rows (CopyTable), and for a result only when its point was reused.
  std::optional<std::int64_t> Existing(const TableSpec& table,
                                       const std::vector<std::string>& columns,
                                       const std::vector<Value>& row) {
    const auto value = [&](const char* name) -> const Value& {
      return row[std::find(columns.begin(), columns.end(), name) - columns.begin()];
    };
    std::optional<Statement> s;
    if (table.match == Match::kPointIdentity) {
      s.emplace(destination_.Cached("SELECT point_id FROM main.design_point WHERE identity = ?"));
      s->Bind(1, value("identity").text);
    } else if (table.match == Match::kOkResult && value("status").text == "ok" &&
               reused_targets_["design_point"].count(value("point_id").integer)) {
      // Only a point the destination had can have a result there.
      s.emplace(destination_.Cached(
          "SELECT result_id FROM main.result WHERE point_id = ? AND status = 'ok'"));
      s->Bind(1, value("point_id").integer);
    } else {
      return std::nullopt;
    }
    if (!s->Step()) return std::nullopt;
    ++(table.match == Match::kPointIdentity ? summary_.reused_points : summary_.reused_results);
    return s->Int(0);
  }

  Connection& source_;
  Connection& destination_;
  CopySummary& summary_;
  std::unordered_map<std::string, std::unordered_map<std::int64_t, std::int64_t>> maps_;
  std::unordered_map<std::string, std::unordered_set<std::int64_t>> reused_;  // source ids
  std::unordered_map<std::string, std::unordered_set<std::int64_t>> reused_targets_;
  std::vector<std::pair<std::int64_t, std::int64_t>> result_evaluations_;
};

}  // namespace

std::vector<std::string> KnownCopyTables() {
  std::set<std::string> names(kLeftTables.begin(), kLeftTables.end());
  for (const TableSpec& t : Tables("(0)")) names.insert(t.name);
  return {names.begin(), names.end()};
}

CopySummary CopyStudies(Connection& source, Connection& destination,
                        const std::optional<std::string>& study) {
  const int from_version = SchemaVersion(source);
  const int to_version = SchemaVersion(destination);
  if (from_version != to_version) {
    throw InputError(fmt::format(
        "db copy: the source has schema version {} and the destination {}; `rotorstudy db "
        "upgrade` the older one first",
        from_version, to_version));
  }
  // Every table of the source must be one the copy knows: a newer table is refused, not lost.
  const std::vector<std::string> known = KnownCopyTables();
  const std::vector<std::string> tables = TableNames(source);
  for (const std::string& table : tables) {
    if (!std::binary_search(known.begin(), known.end(), table)) {
      throw InputError(fmt::format(
          "db copy: the source has a table '{}' that db copy does not know; nothing was copied",
          table));
    }
  }

  Transaction snapshot(source, TransactionMode::kDeferred);
  std::vector<std::pair<std::int64_t, std::string>> studies;
  {
    Statement s = source.Prepare(
        "SELECT study_id, name FROM main.study WHERE CAST(? AS TEXT) IS NULL OR name = ? "
        "ORDER BY study_id");
    s.Bind(1, study);
    s.Bind(2, study);
    while (s.Step()) studies.emplace_back(s.Int(0), s.Text(1));
  }
  if (study && studies.empty()) {
    throw NotFoundError(
        fmt::format("db copy: no study '{}' in {}; nothing was copied", *study, source.path()));
  }
  CopySummary summary;
  if (studies.empty()) return summary;

  Transaction write(destination, TransactionMode::kImmediate);
  // The destination's studies by the views' names (slug, case folded): a copied study may not
  // take a name there, nor views another study has.
  std::map<std::string, std::string> views;
  {
    Statement s = destination.Prepare("SELECT name FROM main.study");
    while (s.Step()) views.emplace(FoldCase(StudySlug(s.Text(0))), s.Text(0));
  }
  for (const auto& [id, name] : studies) {
    const auto [it, fresh] = views.emplace(FoldCase(StudySlug(name)), name);
    if (!fresh && it->second == name) {
      throw InputError(fmt::format(
          "db copy: study '{}' already exists in {}; nothing was copied (delete or rename it "
          "there, or copy another study with --study)",
          name, destination.path()));
    }
    if (!fresh) {
      throw InputError(fmt::format(
          "db copy: study '{}' would share the views v_evaluations_{} of study '{}' in {}; "
          "nothing was copied (rename one of them first)",
          name, StudySlug(name), it->second, destination.path()));
    }
    summary.studies.push_back(name);
  }
  std::string in = "(";
  for (std::size_t i = 0; i < studies.size(); ++i) {
    in += (i ? "," : "") + std::to_string(studies[i].first);
  }
  in += ")";
  Copier copier(source, destination, summary);
  for (const TableSpec& table : Tables(in)) {
    if (std::find(tables.begin(), tables.end(), table.name) == tables.end()) {
      throw InputError(
          fmt::format("db copy: the source has no table '{}'; nothing was copied", table.name));
    }
    copier.CopyTable(table);
  }
  copier.FixResultEvaluations();
  RebuildAllViews(destination);
  write.Commit();
  return summary;
}

}  // namespace rotorstudy::store
