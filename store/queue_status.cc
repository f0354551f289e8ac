// Read-only views of the evaluation queue; see queue_status.h.
#include "store/queue_status.h"

namespace rotorstudy::store {

bool AnyOpenEvaluation(Connection& connection, std::optional<std::int64_t> study_id) {
  Statement s = connection.Cached(
      "SELECT EXISTS (SELECT 1 FROM evaluation WHERE status IN (0, 1) AND (CAST(?1 AS BIGINT) IS "
      "NULL OR "
      "study_id = ?1))");
  s.Bind(1, study_id);
  s.Step();
  return s.Int(0) != 0;
}

std::int64_t CountOpenEvaluations(Connection& connection, std::int64_t study_id) {
  Statement s =
      connection.Cached("SELECT count(*) FROM evaluation WHERE study_id = ? AND status IN (0, 1)");
  s.Bind(1, study_id);
  s.Step();
  return s.Int(0);
}

EvaluationCounts CountEvaluations(Connection& connection, std::optional<std::int64_t> study_id) {
  Statement s = connection.Cached(
      "SELECT count(*), coalesce(sum(status IN (0, 1)), 0), coalesce(sum(status = 2), 0), "
      "coalesce(sum(status = 3), 0) FROM evaluation WHERE CAST(?1 AS BIGINT) IS NULL OR study_id = "
      "?1");
  s.Bind(1, study_id);
  s.Step();
  return {s.Int(0), s.Int(1), s.Int(2), s.Int(3)};
}

QueueStatus LoadQueueStatus(Connection& connection, std::int64_t study_id) {
  QueueStatus status;
  Statement counts = connection.Prepare(
      "SELECT count(*), coalesce(sum(status = 0), 0), coalesce(sum(status = 1), 0), "
      "coalesce(sum(status = 2), 0), coalesce(sum(status = 3), 0), coalesce(sum(status = 4), 0), "
      "coalesce(sum(status = 2 AND cached <> 0), 0), "
      // Throughput over the last ten minutes of finished evaluations, in the database's clock.
      "coalesce(sum(status IN (2, 3) AND finished_at > ((julianday('now') - 2440587.5) * 86400.0 "
      "- 600)), 0), min(CASE WHEN status IN (2, 3) AND finished_at > ((julianday('now') - "
      "2440587.5) * 86400.0 - 600) THEN finished_at END), ((julianday('now') - 2440587.5) * "
      "86400.0), avg(CASE WHEN status = 2 AND cached = 0 THEN (SELECT wall_time_s FROM result r "
      "WHERE r.result_id = evaluation.result_id) END) FROM evaluation WHERE study_id = ?");
  counts.Bind(1, study_id);
  counts.Step();
  status.total = counts.Int(0);
  status.queued = counts.Int(1);
  status.running = counts.Int(2);
  status.done = counts.Int(3);
  status.failed = counts.Int(4);
  status.cancelled = counts.Int(5);
  status.cached = counts.Int(6);
  status.recent_finished = counts.Int(7);
  if (!counts.IsNull(8)) status.first_recent_finished = counts.Double(8);
  status.now = counts.Double(9);
  if (!counts.IsNull(10)) status.mean_wall_time_s = counts.Double(10);

  Statement reasons = connection.Prepare(
      "SELECT count(*), coalesce(error, '(no reason recorded)') FROM evaluation WHERE study_id = "
      "? AND status = 3 GROUP BY error ORDER BY count(*) DESC, error LIMIT 10");
  reasons.Bind(1, study_id);
  while (reasons.Step()) status.failures.push_back({reasons.Int(0), reasons.Text(1)});

  Statement claims = connection.Prepare(
      "SELECT evaluation_id, worker, host, attempts, lease_expires_at - ((julianday('now') - "
      "2440587.5) * 86400.0) FROM evaluation WHERE study_id = ? AND status = 1 ORDER BY "
      "evaluation_id LIMIT 20");
  claims.Bind(1, study_id);
  while (claims.Step()) {
    status.running_claims.push_back(
        {claims.Int(0), claims.Text(1), claims.Text(2), claims.Int(3), claims.Double(4)});
  }
  return status;
}

}  // namespace rotorstudy::store
