// Steps shared by the single- and multi-objective EGO proposals: choosing the rows to fit, fitting
// the objective and constraint surrogates with derived seeds, describing a chosen design under
// the fitted models, and the space-filling fallback that keeps a proposal from ever stalling.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/sbo/ego/batch_selection.h"
#include "engine/sbo/ego/history.h"
#include "engine/sbo/ego/infill_model.h"
#include "engine/sbo/ego/infill_search.h"
#include "engine/sbo/ego/propose.h"
#include "engine/sbo/ego/response_transform.h"
#include "engine/sbo/surrogates/surrogate.h"

namespace rotorstudy::sbo {

// The surrogates of one iteration and the data they were fit to.
struct EgoModels {
  bool ok = false;      // false: too few usable rows or a fit rejected its data (see failure)
  std::string failure;  // why not ok
  std::vector<std::string> notes;
  std::vector<int> fit_rows, excluded_rows;
  Eigen::MatrixXd X;  // fit rows of history.x
  Eigen::MatrixXd Y;  // fit rows of history.objectives (objective 0 transformed by `transform`)
  Eigen::MatrixXd G;  // fit rows of history.constraints
  std::vector<std::shared_ptr<const Surrogate>> objectives, constraints;
  // Single objective: the transformation the objective was modelled in (EgoSettings::
  // response_transform) and, when chosen automatically, each admissible candidate's
  // leave-one-out log density (response_transform.h), recorded with the models.
  ResponseTransform transform = ResponseTransform::kNone;
  nlohmann::json transform_scores = nlohmann::json::object();
};

// Usable rows (history.h) without exact duplicate design rows, each objective fit with
// DeriveSeed(seed, "ego-fit-objective", i) and each constraint with DeriveSeed(seed,
// "ego-fit-constraint", k). A single objective is first transformed as settings.response_transform
// says (auto: every admissible transformation fit with the same seed, the best leave-one-out
// log density kept; ties to none, log, neg-log-neg in that order).
EgoModels FitEgoModels(const History& history, const EgoSettings& settings, std::uint64_t seed);

// Copies fit rows, exclusions, descriptions, summaries, best feasible values and response
// ranges into the proposal.
void RecordModels(const History& history, const EgoModels& models, double feasibility_tolerance,
                  Proposal* proposal);

// The criterion scales of ga-updating from the fitted data.
InfillScales ScalesFromData(const EgoModels& models);

// Up to 5 anchor designs per objective for the pool's perturbations: the best feasible fit rows of
// each objective (interleaved across objectives), or, with nothing feasible, the rows with the
// smallest total constraint violation.
Eigen::MatrixXd AnchorDesigns(const EgoModels& models, double feasibility_tolerance);

// A proposed point described under `model` (which may be null: no models, fields left empty).
ProposedPoint DescribePoint(const InfillModel* model, const Eigen::VectorXd& x, PointSource source,
                            double criterion);

// Adds pool rows farthest from every evaluated and accepted design (maximin, one at a time, ties
// to the first row) until the batch has `batch_size` members or no acceptable row is left.
void FillSpaceFilling(const Eigen::MatrixXd& pool, int batch_size, const InfillModel* model,
                      BatchSelector* selector, Proposal* proposal);

// Sets status and message from the batch size reached and appends the selector's rejection
// summary to the notes.
void FinishProposal(int batch_size, const BatchSelector& selector, Proposal* proposal);

// The checks every multi-objective proposal makes first: the history is valid and has at least
// two objectives. Returns their number; `method` names the proposal in the InputError.
int RequireMultiObjectiveHistory(const History& history, const char* method);

// The start every proposal shares: w and NaN criteria for `num_objectives`, the models fitted
// and recorded, and the candidate pool (DeriveSeed(seed, "ego-pool")). When the models could
// not be fitted it also fills the batch by space filling and finishes the proposal as
// kInsufficientData, and returns false: the proposal is complete.
bool StartProposal(const History& history, const EgoSettings& settings, std::uint64_t seed,
                   int num_objectives, BatchSelector* selector, EgoModels* models,
                   Eigen::MatrixXd* pool, Proposal* proposal);

// The cheap constraints' search violation (CheapConstraints::SearchViolation) when the search
// applies them (EgoSettings::cheap_in_search), else an empty function.
PointFunction CheapSearchViolation(const EgoSettings& settings);

}  // namespace rotorstudy::sbo
