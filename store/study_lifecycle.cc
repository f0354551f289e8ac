// Deleting and renaming a study; see study_lifecycle.h.
#include "store/study_lifecycle.h"

#include <fmt/format.h>

#include "engine/core/errors.h"
#include "engine/problem/spec/study_spec.h"
#include "store/sql_util.h"
#include "store/study_store.h"
#include "store/views.h"

namespace rotorstudy::store {
namespace {

std::int64_t Count(Connection& connection, const std::string& table, std::int64_t study_id,
                   const std::string& where = "") {
  Statement s =
      connection.Prepare(fmt::format("SELECT count(*) FROM {} WHERE study_id = ?{}", table, where));
  s.Bind(1, study_id);
  s.Step();
  return s.Int(0);
}

}  // namespace

StudyFootprint LoadStudyFootprint(Connection& connection, std::int64_t study_id) {
  StudyFootprint f;
  f.evaluations = Count(connection, "evaluation", study_id);
  f.running = Count(connection, "evaluation", study_id, " AND status = 1");
  f.samples = Count(connection, "sample", study_id);
  f.fits = Count(connection, "surrogate_fit", study_id);
  f.ego_runs = Count(connection, "ego_run", study_id);
  f.pareto_sets = Count(connection, "pareto_set", study_id);
  f.optimization_runs = Count(connection, "optimization_run", study_id);
  f.sensitivity_runs = Count(connection, "sensitivity_run", study_id);
  f.driver_holds =
      Count(connection, "ego_driver", study_id, fmt::format(" AND lease_until > {}", kNowSql)) > 0;
  return f;
}

StudyFootprint DeleteStudy(Connection& connection, const std::string& name) {
  StudyFootprint footprint;
  WithRetry([&] {
    Transaction tx(connection);
    const StudyRecord study = LoadStudy(connection, name);
    footprint = LoadStudyFootprint(connection, study.id);
    if (footprint.running > 0) {
      throw InputError(fmt::format(
          "study '{}' has {} running evaluation(s); `rotorstudy cancel {} --running` first, or "
          "wait for the workers",
          name, footprint.running, name));
    }
    if (footprint.driver_holds) {
      throw InputError(fmt::format(
          "an `ego` driver holds study '{}'; stop it (Ctrl-C) before deleting the study", name));
    }
    // Children before parents: PostgreSQL checks a reference when the cascade that removes
    // the referenced row runs, not when the whole delete ends, so the rows that point at the
    // study's evaluations, fits and samples go first (SQLite ends in the same state).
    for (const char* table : {"active_run", "sensitivity_run", "optimization_run", "ego_run",
                              "pareto_set", "surrogate_fit", "evaluation", "study"}) {
      Statement s = connection.Prepare(fmt::format("DELETE FROM {} WHERE study_id = ?", table));
      s.Bind(1, study.id);
      s.Run();
    }
    RebuildAllViews(connection);
    tx.Commit();
  });
  return footprint;
}

void RenameStudy(Connection& connection, const std::string& name, const std::string& new_name) {
  if (!problem::IsValidStudyName(new_name)) {
    throw InputError(fmt::format(
        "'{}' is not a valid study name (a letter, then letters, digits, '_', '.', '-'; at most "
        "64)",
        new_name));
  }
  WithRetry([&] {
    Transaction tx(connection);
    const StudyRecord study = LoadStudy(connection, name);
    CheckStudyNameFree(connection, new_name, study.id);
    Statement s = connection.Prepare("UPDATE study SET name = ? WHERE study_id = ?");
    s.Bind(1, new_name).Bind(2, study.id);
    s.Run();
    RebuildAllViews(connection);
    tx.Commit();
  });
}

}  // namespace rotorstudy::store
