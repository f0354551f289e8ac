// Repository of active/passive runs (`rotorstudy active sequential`, issue 18, migration 0011):
// an active_run per run, linking the passive parent evaluation of a study to every evaluation
// of the comparison (active_run_member: design, treatment, W_α), queryable in v_active_runs.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/sqlite.h"

namespace rotorstudy::store {

struct ActiveRunMember {
  std::string design;             // baseline | optimum
  std::string treatment;          // no_flaps | flaps_undeflected | hhc
  std::optional<double> w_alpha;  // set for hhc
  std::int64_t evaluation_id = 0;
};

struct NewActiveRun {
  std::int64_t study_id = 0;
  std::string approach = "sequential";
  std::int64_t parent_evaluation_id = 0;
  std::string control;
  std::vector<ActiveRunMember> members;
};

// Records the run and its members in one transaction; returns the run id.
std::int64_t RecordActiveRun(Connection& connection, const NewActiveRun& run);

}  // namespace rotorstudy::store
