// The data of `report NAME --html FILE` (issue 21), gathered read-only in one plain structure
// for the CLI to render: the study's summary, its queue, every evaluation, the best feasible
// designs, EGO convergence, the Pareto front of a multi-objective study, surrogate fits,
// sensitivity runs and, for rotor studies, the best design's detail (hub-load histories, disk
// grids) and its rotating frequencies over rotor speed (fan plot). Sections a study does not have
// are empty; the CLI says so instead of drawing them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/blade_fan.h"
#include "app/ego_convergence.h"
#include "app/pareto_service.h"
#include "app/study_status.h"
#include "store/fit_store.h"
#include "store/report_reads.h"
#include "store/study_store.h"

namespace rotorstudy::app {

struct RotorReport {
  std::int64_t evaluation_id = 0;          // the best feasible design's (first objective)
  std::vector<double> x;                   // its design [variable units]
  std::optional<std::string> detail_json;  // its result detail (histories, disk grids)
  FanData fan;
};

struct StudyReport {
  StudyStatus status;  // holds the study record (spec, variables, outputs, identity)
  std::vector<store::ReportEvaluationRow> evaluations;
  // Indices into `evaluations` of the best feasible done evaluations by the first objective
  // (at most 10, ascending).
  std::vector<int> best;
  std::string best_objective;  // the output they are ranked by (empty: no objective)
  EgoConvergence ego;
  std::optional<ParetoOutcome> pareto;  // multi-objective studies with a feasible design
  std::string pareto_message;           // why there is no front, when there is none
  std::vector<store::FitRecord> fits;
  std::vector<store::SensitivityRunRecord> sensitivity;
  std::optional<RotorReport> rotor;
  bool open = false;  // the study has queued or running evaluations
};

// Opens the database read-only (several times; each part is consistent on its own). Throws
// NotFoundError for an unknown study.
StudyReport LoadStudyReport(const std::string& db_path, const std::string& study_name);

// Whether the study has queued or running evaluations (for `report --watch`).
bool StudyHasOpenEvaluations(const std::string& db_path, const std::string& study_name);

}  // namespace rotorstudy::app
