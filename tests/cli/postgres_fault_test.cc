// Fault injection on a real PostgreSQL 15 cluster (tests/support/postgres_cluster.h), as
// tests/cli/fault_injection_test.cc does on SQLite: a fault at every statement of a claim and of a
// worker's batch step. (Its own binary, so that each cluster test stays short.)
#include "store/database.h"
#include "tests/cli/cli_fixture.h"
#include "tests/support/postgres_cluster.h"

namespace rotorstudy::testing {
namespace {

long long PgInt(store::Connection& db, const std::string& sql) {
  store::Statement s = db.Prepare(sql);
  return s.Step() ? s.Int(0) : -1;
}

class PostgresFault : public CliTest {
 protected:
  PostgresFault() { db_ = PostgresCluster::Instance().NewDatabase(); }
};

// Fault injection on PostgreSQL (store/fault_injection.h, as tests/cli/fault_injection_test.cc
// does on SQLite): a worker that fails or crashes at the k-th statement of a claim or of a batch
// step (the batch's write-backs and the next claims, one transaction), for every k, leaves the
// store whole (nothing done without its ok result, nothing running without a lease, no result
// without its evaluation), and a normal worker then finishes every evaluation exactly once.
TEST_F(PostgresFault, ClaimsAndBatchStepsSurviveAFaultAtEveryStatement) {
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  MustSucceed(Rs({"sample", "branin", "--olh", "4", "--iterations", "1"}));
  const std::string template_name =
      db_.substr(db_.find("@/") + 2, db_.find('?') - db_.find("@/") - 2);
  const std::string template_uri = db_;
  int copies = 0;
  for (const char* operation : {"claim", "write-back"}) {
    for (const char* mode : {"error", "crash"}) {
      bool completed = false;
      for (int k = 1; k <= 40 && !completed; ++k) {
        const std::string context = fmt::format("{}:{}:{}", operation, k, mode);
        const std::string copy = fmt::format("{}_f{}", template_name, ++copies);
        PostgresCluster::Instance().Admin("CREATE DATABASE " + copy + " TEMPLATE " + template_name);
        db_ = PostgresCluster::Instance().Uri(copy);
        const RunResult faulty = Rs({"worker", "--until-idle", "--quiet", "--lease", "1"},
                                    {{"ROTORSTUDY_FAULT", context}});
        completed = faulty.exit_code == 0;
        if (!completed) {
          if (std::string(mode) == "crash") {
            EXPECT_EQ(faulty.exit_code, 86) << context << faulty.err;
          } else {
            EXPECT_NE(faulty.err.find("injected fault"), std::string::npos)
                << context << faulty.err;
          }
        }
        {
          store::Connection db = store::Connection::Open(db_);
          EXPECT_EQ(PgInt(db,
                          "SELECT count(*) FROM evaluation e LEFT JOIN result r USING (result_id) "
                          "WHERE e.status = 2 AND (r.result_id IS NULL OR r.status <> 'ok')"),
                    0)
              << context << ": done without an ok result";
          EXPECT_EQ(PgInt(db,
                          "SELECT count(*) FROM evaluation WHERE status = 1 AND (claim_token IS "
                          "NULL OR lease_expires_at IS NULL)"),
                    0)
              << context << ": running without a lease";
          EXPECT_EQ(PgInt(db,
                          "SELECT count(*) FROM result r WHERE NOT EXISTS (SELECT 1 FROM "
                          "evaluation e WHERE e.evaluation_id = r.evaluation_id)"),
                    0)
              << context << ": result without its evaluation";
          EXPECT_EQ(PgInt(db,
                          "SELECT count(*) FROM evaluation e WHERE e.status = 1 AND NOT EXISTS "
                          "(SELECT 1 FROM evaluation_attempt a WHERE a.evaluation_id = "
                          "e.evaluation_id AND a.attempt = e.attempts AND a.outcome IS NULL)"),
                    0)
              << context << ": running without its open attempt";
        }
        MustSucceed(Rs({"worker", "--until-idle", "--quiet", "--lease", "1"}));
        store::Connection db = store::Connection::Open(db_);
        EXPECT_EQ(PgInt(db, "SELECT count(*) FROM evaluation WHERE status <> 2"), 0) << context;
        EXPECT_EQ(PgInt(db, "SELECT count(*) FROM result"), 4) << context;
        EXPECT_EQ(PgInt(db, "SELECT count(*) FROM evaluation_attempt WHERE outcome = 'done'"), 4)
            << context;
      }
      EXPECT_TRUE(completed) << operation << " " << mode << " never completed";
    }
  }
  db_ = template_uri;
}

}  // namespace
}  // namespace rotorstudy::testing
