// Generated views: for each study a wide view with one typed column per design variable and per
// output (named as in the spec), its best rows, and the global views over all studies.
//   v_evaluations_<slug>, v_best_<slug>   one study (slug: the name with '.'/'-' as '_')
//   v_evaluations, v_best                 every study, with a leading `study` column
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "store/sqlite.h"

namespace rotorstudy::store {

// Column names every evaluation view has; design variables and outputs may not use them.
const std::set<std::string>& ReservedColumnNames();

// SQLite compares identifiers (view and column names) without regard to ASCII case; so do these.
std::string FoldCase(const std::string& identifier);

// What a new study's views will hold, for CheckViewCapacity.
struct StudyViewShape {
  std::string name;
  std::vector<std::string> variables;
  std::vector<std::string> outputs;
  std::size_t objectives = 0;
  std::size_t constraints = 0;
  std::size_t conditions = 0;
};

// Refuses (SpecError, naming the count and the limit) a new study whose views SQLite could not
// hold next to the studies already in the file: the widest view (v_best, and the global unions
// over every study's columns) must stay kViewColumnMargin columns below SQLITE_LIMIT_COLUMN
// (2000 by default), its feasibility test (two levels per constraint) kViewColumnMargin levels
// within SQLite's expression depth (1000 by default: 450 constraints), and its UNION ALL
// arms (v_best: objectives × conditions; the global views: one per study) within
// SQLITE_LIMIT_COMPOUND_SELECT. Otherwise the views would be created but every query of them,
// and of the global views of every other study, would fail.
inline constexpr int kViewColumnMargin = 100;
void CheckViewCapacity(Connection& connection, const StudyViewShape& study);

// The view-name suffix of a study name.
std::string StudySlug(const std::string& study_name);

// Names of the typed output columns of the result table (f, f1, f2, and later migrations').
std::set<std::string> ResultOutputColumns(Connection& connection);

// Drops and recreates every generated view (the per-study ones and the global unions). Runs
// inside the caller's transaction.
void RebuildAllViews(Connection& connection);

// Creates a study's two views and refreshes the global unions (inside the caller's transaction).
void CreateStudyViews(Connection& connection, std::int64_t study_id);

// On a read-only connection: TEMP views v_evaluations and v_best for one study, shadowing the
// global ones, so `rotorstudy query NAME` sees only that study's columns.
void CreateScopedTempViews(Connection& connection, const std::string& study_name);

}  // namespace rotorstudy::store
