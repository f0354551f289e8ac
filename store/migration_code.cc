// Migration code; see migration_code.h.
#include "store/migration_code.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/problem/evaluator_factory.h"
#include "engine/problem/spec/study_spec.h"
#include "store/study_store.h"

namespace rotorstudy::store {
namespace {

struct StoredStudy {
  std::int64_t id = 0;
  std::string name, spec_text, spec_dir, identity;
};

// The identity a command study got before migration 0006 (CommandEvaluator, command:v1).
std::string CommandIdentityV1(const problem::CommandSpec& command) {
  const nlohmann::json argv = command.argv;
  return fmt::format("command:v1;argv={};version={};cwd={}", argv.dump(), command.version,
                     command.working_directory);
}

// The current evaluator identity of a stored command study whose identity is still the v1 one,
// or nothing (another kind of identity, a spec this binary no longer resolves).
std::optional<std::string> NewCommandIdentity(const StoredStudy& study) {
  try {
    const problem::StudySpec spec = problem::ParseStudySpec(
        study.spec_text, fmt::format("(stored spec of study '{}')", study.name), study.spec_dir);
    if (spec.kind != problem::ProblemKind::kCommand) return std::nullopt;
    if (CommandIdentityV1(spec.command) != study.identity) return std::nullopt;
    const std::string identity = problem::ResolveStudy(spec).evaluator->Identity();
    if (identity == study.identity) return std::nullopt;
    return identity;
  } catch (const std::exception&) {
    return std::nullopt;  // left as it is: its evaluations fail with both identities named
  }
}

// Moves everything of the study that names `from` to `to`: its evaluations, the results they
// produced, its samples, EGO proposals, optimization candidates and HHC runs.
void MovePoint(Connection& c, std::int64_t study_id, std::int64_t from, std::int64_t to) {
  const char* statements[] = {
      "UPDATE result SET point_id = ?3 WHERE point_id = ?2 AND evaluation_id IN (SELECT "
      "evaluation_id FROM evaluation WHERE study_id = ?1 AND point_id = ?2)",
      "UPDATE evaluation SET point_id = ?3 WHERE study_id = ?1 AND point_id = ?2",
      "UPDATE sample_point SET point_id = ?3 WHERE point_id = ?2 AND sample_id IN (SELECT "
      "sample_id FROM sample WHERE study_id = ?1)",
      "UPDATE ego_proposal SET point_id = ?3 WHERE point_id = ?2 AND ego_run_id IN (SELECT "
      "ego_run_id FROM ego_run WHERE study_id = ?1)",
      "UPDATE optimization_candidate SET point_id = ?3 WHERE point_id = ?2 AND "
      "optimization_run_id IN (SELECT optimization_run_id FROM optimization_run WHERE study_id = "
      "?1)",
      "UPDATE hhc_run SET point_id = ?3 WHERE point_id = ?2 AND study_id = ?1",
  };
  for (const char* sql : statements) {
    Statement s = c.Cached(sql);
    s.Bind(1, study_id).Bind(2, from).Bind(3, to);
    s.Run();
  }
}

void RekeyStudy(Connection& c, const StoredStudy& study, const std::string& identity) {
  Statement update = c.Prepare("UPDATE study SET evaluator_identity = ? WHERE study_id = ?");
  update.Bind(1, identity).Bind(2, study.id);
  update.Run();
  struct Point {
    std::int64_t id;
    std::string condition_text, fidelity;
  };
  std::vector<Point> points;
  Statement s = c.Prepare(
      "SELECT DISTINCT p.point_id, p.condition_text, p.fidelity_text FROM evaluation e JOIN "
      "design_point p ON p.point_id = e.point_id WHERE e.study_id = ? ORDER BY p.point_id");
  s.Bind(1, study.id);
  while (s.Step()) points.push_back({s.Int(0), s.Text(1), s.Text(2)});
  for (const Point& p : points) {
    const DesignVector x = LoadPoint(c, p.id);
    const std::int64_t to = UpsertPointByParts(c, identity, p.condition_text, p.fidelity, x);
    MovePoint(c, study.id, p.id, to);
  }
}

// Evaluations whose result now sits at another point were cache hits on a problem that is no
// longer theirs: linked to their own point's result if it has one, else queued again.
int RelinkOrRequeue(Connection& c) {
  std::vector<std::pair<std::int64_t, std::int64_t>> stale;  // evaluation, its point
  Statement s = c.Prepare(
      "SELECT e.evaluation_id, e.point_id FROM evaluation e JOIN result r ON r.result_id = "
      "e.result_id WHERE r.point_id <> e.point_id ORDER BY e.evaluation_id");
  while (s.Step()) stale.emplace_back(s.Int(0), s.Int(1));
  Statement own = c.Prepare("SELECT result_id FROM result WHERE point_id = ? AND status = 'ok'");
  Statement link =
      c.Prepare("UPDATE evaluation SET result_id = ?, cached = 1 WHERE evaluation_id = ?");
  Statement requeue = c.Prepare(
      "UPDATE evaluation SET status = 0, result_id = NULL, cached = 0, attempts = 0, worker = "
      "NULL, host = NULL, claim_token = NULL, lease_expires_at = NULL, started_at = NULL, "
      "finished_at = NULL, error = NULL WHERE evaluation_id = ?");
  int requeued = 0;
  for (const auto& [evaluation, point] : stale) {
    own.Reset();
    own.Bind(1, point);
    if (own.Step()) {
      link.Reset();
      link.Bind(1, own.Int(0)).Bind(2, evaluation);
      link.Run();
      continue;
    }
    requeue.Reset();
    requeue.Bind(1, evaluation);
    requeue.Run();
    ++requeued;
  }
  return requeued;
}

}  // namespace

int RekeyCommandIdentities(Connection& connection) {
  std::vector<StoredStudy> studies;
  Statement s = connection.Prepare(
      "SELECT study_id, name, spec_text, spec_dir, evaluator_identity FROM study WHERE kind = "
      "'command' ORDER BY study_id");
  while (s.Step()) studies.push_back({s.Int(0), s.Text(1), s.Text(2), s.Text(3), s.Text(4)});
  bool changed = false;
  for (const StoredStudy& study : studies) {
    const std::optional<std::string> identity = NewCommandIdentity(study);
    if (!identity) continue;
    RekeyStudy(connection, study, *identity);
    changed = true;
  }
  return changed ? RelinkOrRequeue(connection) : 0;
}

void RunMigrationCode(Connection& connection, int version) {
  if (version == 6) RekeyCommandIdentities(connection);
}

}  // namespace rotorstudy::store
