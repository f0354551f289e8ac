// Reads for `report`; see report_reads.h.
#include "store/report_reads.h"

#include <limits>

#include "store/sql_util.h"
#include "store/views.h"

namespace rotorstudy::store {

std::vector<ReportEvaluationRow> LoadReportEvaluations(Connection& connection,
                                                       const StudyRecord& study) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string sql = "SELECT evaluation_id, status, condition, origin, feasible, error";
  for (const auto& v : study.space.variables()) sql += ", " + QuoteIdentifier(v.name);
  for (const auto& o : study.outputs) sql += ", " + QuoteIdentifier(o.spec.name);
  sql += " FROM " + QuoteIdentifier("v_evaluations_" + StudySlug(study.name)) +
         " ORDER BY evaluation_id";
  Statement s = connection.Prepare(sql);
  const int d = static_cast<int>(study.space.dimension());
  std::vector<ReportEvaluationRow> rows;
  while (s.Step()) {
    ReportEvaluationRow row;
    row.evaluation_id = s.Int(0);
    row.status = ParseEvalStatus(s.Text(1));
    row.condition = s.Text(2);
    row.origin = s.OptionalText(3).value_or("");
    if (!s.IsNull(4)) row.feasible = s.Int(4) != 0;
    row.error = s.OptionalText(5).value_or("");
    row.x.resize(static_cast<std::size_t>(d));
    for (int j = 0; j < d; ++j) {
      row.x[static_cast<std::size_t>(j)] = s.IsNull(6 + j) ? kNaN : s.Double(6 + j);
    }
    for (std::size_t k = 0; k < study.outputs.size(); ++k) {
      const int column = 6 + d + static_cast<int>(k);
      row.values.push_back(s.IsNull(column) ? kNaN : s.Double(column));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::optional<std::string> LoadEvaluationDetail(Connection& connection,
                                                std::int64_t evaluation_id) {
  Statement s = connection.Prepare(
      "SELECT r.detail_json FROM evaluation e JOIN result r ON r.result_id = e.result_id "
      "WHERE e.evaluation_id = ?");
  s.Bind(1, evaluation_id);
  if (!s.Step() || s.IsNull(0)) return std::nullopt;
  return s.Text(0);
}

std::vector<SensitivityRunRecord> ListSensitivityRuns(Connection& connection,
                                                      std::int64_t study_id) {
  std::vector<SensitivityRunRecord> runs;
  {
    Statement s = connection.Prepare(
        "SELECT g.sensitivity_run_id, coalesce(g.ordinal, 0), g.fit_id, f.response, "
        "f.surrogate, g.method, g.samples, coalesce(g.confidence_level, 0.95), g.threshold "
        "FROM sensitivity_run g JOIN surrogate_fit f ON f.fit_id = g.fit_id "
        "WHERE g.study_id = ? ORDER BY g.ordinal, g.sensitivity_run_id");
    s.Bind(1, study_id);
    while (s.Step()) {
      SensitivityRunRecord run;
      run.id = s.Int(0);
      run.ordinal = static_cast<int>(s.Int(1));
      run.fit_id = s.Int(2);
      run.response = s.OptionalText(3).value_or("");
      run.surrogate = s.OptionalText(4).value_or("");
      run.method = s.Text(5);
      run.samples = static_cast<int>(s.Int(6));
      run.confidence_level = s.Double(7);
      run.threshold = s.OptionalDouble(8);
      runs.push_back(std::move(run));
    }
  }
  for (SensitivityRunRecord& run : runs) {
    Statement s = connection.Prepare(
        "SELECT variable, coalesce(position, 0), first, first_low, first_high, first_se, total, "
        "total_low, total_high, total_se, kept FROM sensitivity_index "
        "WHERE sensitivity_run_id = ? ORDER BY position, variable");
    s.Bind(1, run.id);
    while (s.Step()) {
      SensitivityIndexRow row;
      row.variable = s.Text(0);
      row.position = static_cast<int>(s.Int(1));
      row.first = s.Double(2);
      row.first_low = s.OptionalDouble(3).value_or(row.first);
      row.first_high = s.OptionalDouble(4).value_or(row.first);
      row.first_se = s.OptionalDouble(5).value_or(0.0);
      row.total = s.Double(6);
      row.total_low = s.OptionalDouble(7).value_or(row.total);
      row.total_high = s.OptionalDouble(8).value_or(row.total);
      row.total_se = s.OptionalDouble(9).value_or(0.0);
      if (!s.IsNull(10)) row.kept = s.Int(10) != 0;
      run.indices.push_back(std::move(row));
    }
  }
  return runs;
}

}  // namespace rotorstudy::store
