// The data of a study report; see report_service.h.
#include "app/report_service.h"

#include <algorithm>
#include <cmath>

#include "app/open_store.h"
#include "engine/core/errors.h"
#include "store/queue_status.h"

namespace rotorstudy::app {
namespace {

constexpr std::size_t kBestDesigns = 10;

int OutputIndex(const store::StudyRecord& study, const std::string& name) {
  for (std::size_t k = 0; k < study.outputs.size(); ++k) {
    if (study.outputs[k].spec.name == name) return static_cast<int>(k);
  }
  return -1;
}

}  // namespace

StudyReport LoadStudyReport(const std::string& db_path, const std::string& study_name) {
  StudyReport report;
  report.status = LoadStudyStatus(db_path, study_name);
  const store::StudyRecord& study = report.status.study;
  report.open = report.status.queued + report.status.running > 0;
  {
    store::Connection db = OpenStore(db_path, StoreAccess::kRead);
    report.evaluations = store::LoadReportEvaluations(db, study);
    report.fits = store::ListFits(db, study);
    report.sensitivity = store::ListSensitivityRuns(db, study.id);
  }
  const std::vector<std::string> objectives = study.Objectives();
  if (!objectives.empty()) {
    report.best_objective = objectives.front();
    const int k = OutputIndex(study, report.best_objective);
    std::vector<int> rows;
    for (std::size_t i = 0; i < report.evaluations.size(); ++i) {
      const store::ReportEvaluationRow& e = report.evaluations[i];
      if (e.status == store::EvalStatus::kDone && e.feasible.value_or(false) && k >= 0 &&
          std::isfinite(e.values[static_cast<std::size_t>(k)])) {
        rows.push_back(static_cast<int>(i));
      }
    }
    std::stable_sort(rows.begin(), rows.end(), [&](int a, int b) {
      return report.evaluations[static_cast<std::size_t>(a)].values[static_cast<std::size_t>(k)] <
             report.evaluations[static_cast<std::size_t>(b)].values[static_cast<std::size_t>(k)];
    });
    if (rows.size() > kBestDesigns) rows.resize(kBestDesigns);
    report.best = rows;
  }
  report.ego = LoadEgoConvergence(db_path, study_name);
  if (objectives.size() * study.conditions.size() >= 2) {
    try {
      ParetoRequest request;
      request.study = study.name;
      report.pareto = AnalyzeStudyPareto(db_path, request);
    } catch (const InputError& e) {
      report.pareto_message = e.what();
    }
  } else {
    report.pareto_message = "the study has one objective";
  }
  if (study.kind == "rotor" && !report.best.empty()) {
    const store::ReportEvaluationRow& best =
        report.evaluations[static_cast<std::size_t>(report.best.front())];
    RotorReport rotor;
    rotor.evaluation_id = best.evaluation_id;
    rotor.x = best.x;
    {
      store::Connection db = OpenStore(db_path, StoreAccess::kRead);
      rotor.detail_json = store::LoadEvaluationDetail(db, best.evaluation_id);
    }
    try {
      rotor.fan = ComputeFanData(study.spec_text, study.name, study.spec_dir,
                                 study.space.MakeVector(best.x));
    } catch (const Error& e) {
      rotor.fan.message = e.what();
    }
    report.rotor = std::move(rotor);
  }
  return report;
}

bool StudyHasOpenEvaluations(const std::string& db_path, const std::string& study_name) {
  store::Connection db = OpenStore(db_path, StoreAccess::kRead);
  const store::StudyRecord study = store::LoadStudy(db, study_name);
  return store::CountOpenEvaluations(db, study.id) > 0;
}

}  // namespace rotorstudy::app
