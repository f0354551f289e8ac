// The `pareto` use case: the Pareto set of a study's actual feasible evaluations (every design,
// from every sample, EGO run and enqueue, merged and filtered), recorded with its hypervolume and
// reference point.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/design_space.h"
#include "engine/sbo/pareto/pareto_set.h"
#include "store/study_store.h"

namespace rotorstudy::app {

struct ParetoRequest {
  std::string study;
  // "output" (at every condition) or "output@condition"; empty: every objective at every
  // condition.
  std::vector<std::string> objectives;
  std::vector<double> reference;  // empty: nadir + 10 % of the range of the feasible rows
};

struct ParetoMember {
  std::int64_t evaluation_id = 0;  // at the study's first condition
  int row = 0;                     // of the designs / objectives below
  double crowding = 0.0;           // +inf at the front's ends
  double contribution = 0.0;       // exclusive hypervolume
};

struct ParetoOutcome {
  store::StudyRecord study;
  std::int64_t pareto_set_id = 0;
  std::vector<std::string> objective_labels;   // "output", or "output@condition" with several
  std::vector<std::string> objective_outputs;  // the output of each label (for its units)
  // One row per distinct design of the study.
  std::vector<DesignVector> designs;
  Eigen::MatrixXd objectives;  // rows x objectives, objective units
  std::vector<bool> usable;    // feasible rows
  int usable_count = 0;
  sbo::ParetoSet set;
  std::vector<ParetoMember> members;  // in the set's member order
  Eigen::VectorXd reference;
  std::string reference_rule;  // sbo::ToString(ReferenceRule)
};

// Throws InputError for an unknown output, fewer than two objectives or no feasible evaluation,
// UsageError for a reference point of the wrong size.
ParetoOutcome ComputeParetoSet(const std::string& db_path, const ParetoRequest& request);

// The same analysis without recording it (read-only; pareto_set_id is 0), for `report`.
ParetoOutcome AnalyzeStudyPareto(const std::string& db_path, const ParetoRequest& request);

}  // namespace rotorstudy::app
