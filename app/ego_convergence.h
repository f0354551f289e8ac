// The convergence of a study's EGO runs, for `ego status --plot` and `report` (issue 21): per
// run, the best feasible value (the hypervolume for a multi-objective run) against the number of
// designs evaluated, with each iteration's weight w and largest criterion.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "store/study_store.h"

namespace rotorstudy::app {

struct EgoConvergencePoint {
  int iteration = -1;          // -1: the initial history
  int designs = 0;             // designs in the history after it (initial: before iteration 0)
  double best = 0.0;           // best feasible value after it; NaN: none feasible yet
  double w = 0.0;              // the iteration's WEIF weight (NaN for the initial point)
  double max_criterion = 0.0;  // the largest criterion of the proposal (NaN for the initial point)
  bool improved = false;
};

struct EgoRunConvergence {
  int ordinal = 0;
  std::string state;  // running | stopped
  std::string stop_reason;
  bool multi_objective = false;
  std::string value_label;                  // the objective's label with units, or "hypervolume"
  std::string criterion;                    // what max_criterion is: "WEIF", "EHVI", …
  std::vector<EgoConvergencePoint> points;  // initial point, then one per evaluated iteration
};

struct EgoConvergence {
  store::StudyRecord study;
  std::vector<EgoRunConvergence> runs;  // by ordinal
};

// Opens the database read-only. A study without EGO runs has no runs (no error).
EgoConvergence LoadEgoConvergence(const std::string& db_path, const std::string& study_name);

}  // namespace rotorstudy::app
