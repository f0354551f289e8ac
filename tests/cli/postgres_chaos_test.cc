// The kill -9 chaos test on a real PostgreSQL 15 cluster (tests/support/postgres_cluster.h): eight
// worker processes, killed with SIGKILL at random moments (a seeded generator picks victim and
// delay) and restarted, drain a study of a slow external model whose output is its input. Every
// evaluation is done exactly once (one result, one 'done' attempt), none is left queued or
// running, no attempt stays open, and every value is the design's own (f = t, bit for bit).
// The SQLite version is tests/cli/concurrency_test.cc (KilledWorkersLoseNothing…).
#include <signal.h>

#include <chrono>
#include <random>
#include <thread>

#include "store/database.h"
#include "tests/cli/cli_fixture.h"
#include "tests/support/postgres_cluster.h"

namespace rotorstudy::testing {
namespace {

long long PgInt(store::Connection& db, const std::string& sql) {
  store::Statement s = db.Prepare(sql);
  return s.Step() ? s.Int(0) : -1;
}

class PostgresChaos : public CliTest {
 protected:
  PostgresChaos() { db_ = PostgresCluster::Instance().NewDatabase(); }
};

TEST_F(PostgresChaos, EightWorkersKilledAtRandomFinishEveryEvaluationExactlyOnce) {
  // f = t: the model echoes its input's t after 50 ms, so a kill lands mid-evaluation and the
  // stored value can be checked against the design. f is a typed result column, so write-backs
  // take the one-statement path (store/postgres_queue.h). Attempts are not capped in practice.
  const std::string spec = WriteFile(
      "echo.toml",
      "[study]\nname = \"echo\"\nseed = 11\n[problem]\nkind = \"command\"\nargv = [\"sh\", "
      "\"-c\", \"read line; sleep 0.05; echo \\\"$line\\\" | sed 's/.*\\\"t\\\": "
      "*\\\\([-0-9.e+]*\\\\).*/{\\\"f\\\": \\\\1}/'\"]\n"
      "[[design_variables]]\nname = \"t\"\nlower = 0.0\nupper = 1.0\n[[outputs]]\nname = "
      "\"f\"\n[queue]\nmax_attempts = 100\n");
  constexpr int kEvaluations = 240;
  constexpr int kWorkers = 8;
  MustSucceed(Rs({"study", "create", "--spec", spec}));
  MustSucceed(Rs({"sample", "echo", "--olh", std::to_string(kEvaluations), "--iterations", "1"}));
  auto spawn = [&](int slot, int generation) {
    return Spawn({"worker", "--until-idle", "--quiet", "--lease", "1"},
                 dir_.File(fmt::format("w{}-{}.err", slot, generation)));
  };
  std::vector<pid_t> workers;
  for (int i = 0; i < kWorkers; ++i) workers.push_back(spawn(i, 0));
  std::mt19937 rng(20);  // the victims and the moments of the kills
  std::uniform_int_distribution<int> victim(0, kWorkers - 1);
  std::uniform_int_distribution<int> delay_ms(50, 400);
  constexpr int kKills = 10;
  for (int k = 1; k <= kKills; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    const int slot = victim(rng);
    kill(workers[static_cast<std::size_t>(slot)], SIGKILL);
    const int code = Wait(workers[static_cast<std::size_t>(slot)]);
    // A worker that ran out of work before its kill exited 0; any other end is a failure.
    EXPECT_TRUE(code == 128 + SIGKILL || code == 0) << "worker " << slot << " ended with " << code;
    workers[static_cast<std::size_t>(slot)] = spawn(slot, k);
  }
  for (int i = 0; i < kWorkers; ++i) {
    EXPECT_EQ(Wait(workers[static_cast<std::size_t>(i)]), 0) << "worker " << i;
  }
  // The last generation of each slot reported nothing (earlier ones were killed mid-write).
  store::Connection db = store::Connection::Open(db_);
  EXPECT_EQ(PgInt(db, "SELECT count(*) FROM evaluation"), kEvaluations);
  EXPECT_EQ(PgInt(db, "SELECT count(*) FROM evaluation WHERE status = 2"), kEvaluations);
  EXPECT_EQ(PgInt(db, "SELECT count(*) FROM evaluation WHERE status IN (0, 1)"), 0);
  EXPECT_EQ(PgInt(db, "SELECT count(*) FROM result"), kEvaluations);
  EXPECT_EQ(PgInt(db, "SELECT count(DISTINCT evaluation_id) FROM result"), kEvaluations);
  EXPECT_EQ(PgInt(db, "SELECT count(*) FROM evaluation_attempt WHERE outcome = 'done'"),
            kEvaluations);
  EXPECT_EQ(PgInt(db, "SELECT count(*) FROM evaluation_attempt WHERE outcome IS NULL"), 0);
  EXPECT_EQ(PgInt(db,
                  "SELECT count(*) FROM evaluation_attempt WHERE outcome NOT IN ('done', "
                  "'lease-expired')"),
            0);
  // The kills landed mid-evaluation: their claims expired and were run again.
  EXPECT_GE(PgInt(db, "SELECT count(*) FROM evaluation_attempt WHERE outcome = 'lease-expired'"),
            1);
  // Each evaluation's result is its own design's value (f = t), bit for bit.
  EXPECT_EQ(PgInt(db,
                  "SELECT count(*) FROM evaluation e JOIN result r ON r.result_id = e.result_id "
                  "AND r.evaluation_id = e.evaluation_id AND r.point_id = e.point_id JOIN "
                  "point_value v ON v.point_id = e.point_id AND v.position = 0 WHERE r.status = "
                  "'ok' AND r.f = v.value"),
            kEvaluations);
  EXPECT_GE(PgInt(db, "SELECT count(DISTINCT worker) FROM result"), 4);
}

TEST_F(PostgresChaos, KilledWorkersWithClaimBatchesFinishEveryEvaluationExactlyOnce) {
  // A trivial evaluator (hartmann6): each worker claims batches of up to 64 evaluations
  // (app/claim_batch_size.h) and writes each batch back with the next batch's claims in one
  // commit, so a SIGKILL lands with a whole batch claimed, some of it evaluated but not written.
  constexpr int kEvaluations = 1500;
  constexpr int kWorkers = 8;
  MustSucceed(Rs({"study", "create", "--spec", Example("hartmann6.toml")}));
  MustSucceed(
      Rs({"sample", "hartmann6", "--olh", std::to_string(kEvaluations), "--iterations", "1"}));
  auto spawn = [&](int slot, int generation) {
    return Spawn({"worker", "--until-idle", "--quiet", "--lease", "1"},
                 dir_.File(fmt::format("b{}-{}.err", slot, generation)));
  };
  std::vector<pid_t> workers;
  for (int i = 0; i < kWorkers; ++i) workers.push_back(spawn(i, 0));
  // The kills start once the workers are at work (their start-up is no part of the test).
  store::Connection watch = store::Connection::Open(db_);
  while (PgInt(watch, "SELECT count(*) FROM evaluation WHERE status <> 0") == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::mt19937 rng(21);
  std::uniform_int_distribution<int> victim(0, kWorkers - 1);
  std::uniform_int_distribution<int> delay_ms(10, 120);
  for (int k = 1; k <= 10; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    const std::size_t slot = static_cast<std::size_t>(victim(rng));
    kill(workers[slot], SIGKILL);
    const int code = Wait(workers[slot]);
    EXPECT_TRUE(code == 128 + SIGKILL || code == 0) << "worker " << slot << " ended with " << code;
    workers[slot] = spawn(static_cast<int>(slot), k);
  }
  for (int i = 0; i < kWorkers; ++i) {
    EXPECT_EQ(Wait(workers[static_cast<std::size_t>(i)]), 0) << "worker " << i;
  }
  store::Connection& db = watch;
  EXPECT_EQ(PgInt(db, "SELECT count(*) FROM evaluation WHERE status = 2"), kEvaluations);
  EXPECT_EQ(PgInt(db, "SELECT count(*) FROM result"), kEvaluations);
  EXPECT_EQ(PgInt(db, "SELECT count(DISTINCT evaluation_id) FROM result"), kEvaluations);
  EXPECT_EQ(PgInt(db, "SELECT count(*) FROM evaluation_attempt WHERE outcome = 'done'"),
            kEvaluations);
  EXPECT_EQ(PgInt(db, "SELECT count(*) FROM evaluation_attempt WHERE outcome IS NULL"), 0);
  EXPECT_EQ(PgInt(db,
                  "SELECT count(*) FROM evaluation_attempt WHERE outcome NOT IN ('done', "
                  "'lease-expired')"),
            0);
  // Claims were batched: one claim statement (one started_at) took several evaluations.
  EXPECT_GE(PgInt(db,
                  "SELECT max(n) FROM (SELECT count(*) AS n FROM evaluation GROUP BY worker, "
                  "started_at) AS b"),
            8);
  // Kills landed on held batches: their claims expired and were run again.
  EXPECT_GE(PgInt(db, "SELECT count(*) FROM evaluation_attempt WHERE outcome = 'lease-expired'"),
            1);
}

}  // namespace
}  // namespace rotorstudy::testing
