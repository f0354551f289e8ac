// What `report` reads beyond the other repositories (issue 21): a study's evaluations through its
// view with their origin, feasibility and error; a result's detail JSON; the study's recorded
// sensitivity runs with their indices. Read-only; kept in its own file so the store's other
// repositories stay as they are.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/sensitivity_store.h"
#include "store/sqlite.h"
#include "store/study_store.h"

namespace rotorstudy::store {

struct ReportEvaluationRow {
  std::int64_t evaluation_id = 0;
  EvalStatus status = EvalStatus::kQueued;
  std::string condition;         // its name
  std::string origin;            // sample | enqueue | ego | optimize | …
  std::optional<bool> feasible;  // the view's per-study feasibility; nullopt: no result
  std::string error;             // the evaluation's error or the result's reason
  std::vector<double> x;         // [variable units], in study order
  std::vector<double> values;    // every study output in study order; NaN where NULL
};

// Every evaluation of the study in evaluation order, with every output of the study.
std::vector<ReportEvaluationRow> LoadReportEvaluations(Connection& connection,
                                                       const StudyRecord& study);

// The detail JSON of the evaluation's result; nullopt when it has no result or no detail.
std::optional<std::string> LoadEvaluationDetail(Connection& connection, std::int64_t evaluation_id);

struct SensitivityRunRecord {
  std::int64_t id = 0;
  int ordinal = 0;
  std::int64_t fit_id = 0;
  std::string response;   // of the analysed fit
  std::string surrogate;  // of the analysed fit
  std::string method;
  int samples = 0;
  double confidence_level = 0.95;
  std::optional<double> threshold;
  std::vector<SensitivityIndexRow> indices;  // by position
};

// The study's sensitivity runs in ordinal order.
std::vector<SensitivityRunRecord> ListSensitivityRuns(Connection& connection,
                                                      std::int64_t study_id);

}  // namespace rotorstudy::store
