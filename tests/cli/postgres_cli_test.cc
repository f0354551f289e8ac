// The real binary on a real PostgreSQL 15 cluster (tests/support/postgres_cluster.h), selected
// with --db postgresql://…?host=SOCKET_DIR and ROTORSTUDY_DB: study create, sample, enqueue,
// worker processes (one killed mid-evaluation, its claim reclaimed after the lease), status,
// query (read-only, denied functions, timeout) and ego run, end to end.
#include <signal.h>

#include <chrono>
#include <thread>

#include "store/database.h"
#include "tests/cli/cli_fixture.h"
#include "tests/support/postgres_cluster.h"

namespace rotorstudy::testing {
namespace {

// Direct reads of the database under test, through a connection of its own.
class PgDb {
 public:
  explicit PgDb(const std::string& uri) : db_(store::Connection::Open(uri)) {}
  long long Int(const std::string& sql) {
    store::Statement s = db_.Prepare(sql);
    return s.Step() ? s.Int(0) : 0;
  }
  double Real(const std::string& sql) {
    store::Statement s = db_.Prepare(sql);
    return s.Step() ? s.Double(0) : 0.0;
  }

 private:
  store::Connection db_;
};

class PostgresCli : public CliTest {
 protected:
  PostgresCli() { db_ = PostgresCluster::Instance().NewDatabase(); }
};

TEST_F(PostgresCli, CreateSampleWorkStatusAndQuery) {
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  MustSucceed(Rs({"sample", "branin", "--olh", "40", "--iterations", "2"}));
  MustSucceed(Rs({"enqueue", "branin", "--point", "1,2", "--design", "optimum"}));
  // The same point again: idempotent.
  MustSucceed(Rs({"enqueue", "branin", "--point", "1.0,2.0"}));
  PgDb db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.evaluation"), 42);
  const RunResult work = Rs({"worker", "--until-idle", "--jobs", "2", "--quiet"});
  MustSucceed(work);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.evaluation WHERE status = 2"), 42);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.result"), 42);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.evaluation WHERE status = 1"), 0);
  // Branin at its optimum (pi, 2.275): 0.397887 (Dixon and Szegő 1978).
  EXPECT_NEAR(db.Real("SELECT min(f) FROM main.result"), 0.397887, 1e-5);

  const RunResult status = Rs({"status", "branin"});
  MustSucceed(status);
  EXPECT_NE(status.out.find("42"), std::string::npos) << status.out;

  const RunResult count = Rs({"query", "branin", "--csv",
                              "SELECT count(*) AS n, sum(feasible) AS feasible FROM v_evaluations "
                              "WHERE status = 'done'"});
  MustSucceed(count);
  EXPECT_EQ(count.out, "n,feasible\n42,42\n");
  const RunResult best = Rs({"query", "branin", "--csv", "SELECT objective, value FROM v_best"});
  MustSucceed(best);
  EXPECT_EQ(best.out.rfind("objective,value\nf,0.39788", 0), 0u) << best.out;

  // ROTORSTUDY_DB selects the same database.
  const RunResult by_env = RunBinary({"query", "branin", "--csv", "SELECT count(*) FROM v_best"},
                                     {{"ROTORSTUDY_DB", db_}}, dir_.path());
  MustSucceed(by_env);
  EXPECT_EQ(by_env.out, "count\n1\n");
}

// A controlled rotor evaluation (issue 17, fast level) writes its HHC rows on PostgreSQL too: a
// result with typed rows takes the write-back transaction, whose integer columns take the
// engine's numbers.
TEST_F(PostgresCli, HhcRunsAreRecordedWithEveryUpdate) {
  const std::string spec = WriteFile(
      "hhc.toml",
      "[study]\nname = \"hhc\"\nseed = 5\n[problem]\nkind = \"rotor\"\nconfiguration = 1\n"
      "variant = \"table9.1\"\nconditions = [\"bvi\"]\nfidelity = \"fast\"\n[noise]\n"
      "enabled = false\n[flaps]\nlayout = \"dual-servo\"\n[active]\nupdates = 2\n");
  MustSucceed(Rs({"study", "create", "--spec", spec}));
  MustSucceed(Rs({"enqueue", "hhc", "--design", "baseline"}));
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  PgDb db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM v_hhc_updates WHERE study = 'hhc'"), 3);
  EXPECT_EQ(db.Int("SELECT count(*) FROM hhc_transfer"), 2);
  EXPECT_EQ(db.Int("SELECT max(revolutions) FROM hhc_update"),
            db.Int("SELECT revolutions FROM hhc_update WHERE update_index = 0"));
  EXPECT_DOUBLE_EQ(db.Real("SELECT j_v FROM v_hhc_updates WHERE \"update\" = 2"),
                   db.Real("SELECT j_v FROM v_evaluations_hhc"));
  const RunResult q = Rs({"query", "hhc", "--csv",
                          "SELECT count(*) AS n FROM v_hhc_updates u JOIN v_evaluations "
                          "e ON e.evaluation_id = u.evaluation_id"});
  MustSucceed(q);
  EXPECT_EQ(q.out, "n\n3\n");
}

TEST_F(PostgresCli, QueryIsReadOnlyRefusesServerFunctionsAndTimesOut) {
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  MustSucceed(Rs({"sample", "branin", "--olh", "5", "--iterations", "1"}));
  for (const char* write : {"DELETE FROM evaluation", "UPDATE study SET name = 'x'",
                            "WITH d AS (DELETE FROM evaluation RETURNING 1) SELECT * FROM d",
                            "CREATE TABLE t (x int)", "SET default_transaction_read_only = off"}) {
    const RunResult r = Rs({"query", "branin", write});
    EXPECT_EQ(r.exit_code, 1) << write;
    EXPECT_NE(r.err.find("read-only"), std::string::npos) << write << ": " << r.err;
  }
  for (const char* call : {"SELECT pg_read_file('/etc/passwd')", "SELECT pg_sleep(10)",
                           "SELECT \"pg_ls_dir\"('.')", "SELECT lo_import('/etc/passwd')",
                           "SELECT set_config('default_transaction_read_only', 'off', false)"}) {
    const RunResult r = Rs({"query", "branin", call});
    EXPECT_EQ(r.exit_code, 1) << call;
    EXPECT_NE(r.err.find("is not allowed in a query"), std::string::npos) << call << ": " << r.err;
  }
  const RunResult two = Rs({"query", "branin", "SELECT 1; SELECT 2"});
  EXPECT_EQ(two.exit_code, 1);
  EXPECT_NE(two.err.find("single SQL statement"), std::string::npos) << two.err;
  const RunResult slow =
      Rs({"query", "branin", "--timeout", "0.5",
          "SELECT count(*) FROM generate_series(1, 100000000) a, generate_series(1, 100) b"});
  EXPECT_EQ(slow.exit_code, 1);
  EXPECT_NE(slow.err.find("interrupted"), std::string::npos) << slow.err;
  PgDb db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.evaluation"), 5);
}

// The README's reader role ("Running on a cluster"): `query` works for a role without write
// rights, also on a study created after the grants (default privileges), and that role cannot
// write, through the binary or a connection of its own. A superuser's query runs as
// pg_read_all_data, without the superuser's rights.
TEST_F(PostgresCli, QueryWorksForAReadOnlyRoleThatCannotWrite) {
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  MustSucceed(Rs({"sample", "branin", "--olh", "5", "--iterations", "1"}));
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  const std::string name = db_.substr(db_.find("@/") + 2, db_.find('?') - db_.find("@/") - 2);
  // The README's commands, run by the store's owner (here the cluster's user `rotorstudy`).
  PostgresCluster::Instance().Admin(
      "CREATE ROLE reader LOGIN; GRANT USAGE ON SCHEMA main TO reader; GRANT SELECT ON ALL TABLES "
      "IN SCHEMA main TO reader; ALTER DEFAULT PRIVILEGES FOR ROLE rotorstudy IN SCHEMA main "
      "GRANT SELECT ON TABLES TO reader;",
      name);
  std::string reader = db_;
  reader.replace(reader.find("rotorstudy@"), std::string("rotorstudy@").size(), "reader@");
  const auto as_reader = [&](const std::vector<std::string>& args) {
    std::vector<std::string> argv = {"--db", reader, "--quiet"};
    argv.insert(argv.end(), args.begin(), args.end());
    return RunBinary(argv, {}, dir_.path());
  };
  const RunResult count = as_reader(
      {"query", "branin", "--csv",
       "SELECT count(*) AS n, current_user AS who, (SELECT rolsuper FROM pg_roles WHERE rolname "
       "= current_user) AS super FROM v_evaluations WHERE status = 'done'"});
  MustSucceed(count);
  EXPECT_EQ(count.out, "n,who,super\n5,reader,0\n");
  const RunResult best = as_reader({"query", "branin", "--csv", "SELECT objective FROM v_best"});
  MustSucceed(best);
  EXPECT_EQ(best.out, "objective\nf\n");
  // A study created after the grants: its views are readable too.
  MustSucceed(Rs({"study", "create", "--spec", Example("hartmann6.toml")}));
  const RunResult later =
      as_reader({"query", "hartmann6", "--csv", "SELECT count(*) AS n FROM v_evaluations"});
  MustSucceed(later);
  EXPECT_EQ(later.out, "n\n0\n");
  // The reader cannot write: not through the binary's writing commands...
  const RunResult enqueue = as_reader({"enqueue", "branin", "--point", "1,2"});
  EXPECT_NE(enqueue.exit_code, 0);
  EXPECT_NE(enqueue.err.find("permission denied"), std::string::npos) << enqueue.err;
  // ...nor through a connection of its own, outside `query`'s read-only transaction.
  store::ConnectionOptions existing;
  existing.create = false;
  store::Connection direct = store::Connection::Open(reader, existing);
  for (const char* write :
       {"DELETE FROM main.evaluation", "UPDATE main.result SET f = 0",
        "INSERT INTO main.condition_parameter SELECT * FROM main.condition_parameter",
        "CREATE TABLE main.t (x int)", "DROP VIEW main.v_best"}) {
    try {
      direct.Exec(write);
      ADD_FAILURE() << "the reader wrote: " << write;
    } catch (const StoreError& e) {
      EXPECT_EQ(e.kind(), StoreErrorKind::kReadOnly) << write << ": " << e.what();
    }
  }
  PgDb db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.evaluation WHERE status = 2"), 5);
  // The superuser's query runs as pg_read_all_data: a superuser-only function is refused by
  // the server (not by the deny-list, which does not name it).
  const RunResult who = Rs({"query", "branin", "--csv", "SELECT current_user AS who"});
  MustSucceed(who);
  EXPECT_EQ(who.out, "who\npg_read_all_data\n");
  const RunResult logfile = Rs({"query", "branin", "SELECT pg_current_logfile()"});
  EXPECT_EQ(logfile.exit_code, 1);
  EXPECT_NE(logfile.err.find("permission denied"), std::string::npos) << logfile.err;
}

TEST_F(PostgresCli, AKilledWorkersClaimIsReclaimedAndEveryEvaluationFinishesOnce) {
  // A slow external model, so that the kill lands mid-evaluation.
  const std::string spec = WriteFile(
      "slow.toml",
      "[study]\nname = \"slow\"\nseed = 5\n[problem]\nkind = \"command\"\nargv = [\"sh\", \"-c\", "
      "\"cat > /dev/null; sleep 0.2; echo '{\\\"y\\\": 1.5}'\"]\n[[design_variables]]\nname = "
      "\"t\"\nlower = 0.0\nupper = 1.0\n[[outputs]]\nname = \"y\"\n");
  MustSucceed(Rs({"study", "create", "--spec", spec}));
  MustSucceed(Rs({"sample", "slow", "--olh", "12", "--iterations", "1"}));
  PgDb db(db_);
  const pid_t victim =
      Spawn({"worker", "--until-idle", "--quiet", "--lease", "1"}, dir_.File("victim.err"));
  for (int i = 0; i < 400 && db.Int("SELECT count(*) FROM main.evaluation WHERE status = 1") == 0;
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  ASSERT_EQ(db.Int("SELECT count(*) FROM main.evaluation WHERE status = 1"), 1)
      << Slurp(dir_.File("victim.err"));
  kill(victim, SIGKILL);
  EXPECT_EQ(Wait(victim), 128 + SIGKILL);
  // The killed worker's claim stays running until its lease (1 s) runs out; then two workers
  // take it back along with the rest.
  const RunResult rest = Rs({"worker", "--until-idle", "--jobs", "2", "--quiet", "--lease", "1"});
  MustSucceed(rest);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.evaluation WHERE status = 2"), 12);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.evaluation WHERE status <> 2"), 0);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.result"), 12);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.evaluation_attempt WHERE outcome = 'lease-expired'"),
            1);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.evaluation_attempt WHERE outcome = 'done'"), 12);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.evaluation WHERE attempts = 2"), 1);
}

TEST_F(PostgresCli, EgoRunDrivesTheStudyToItsBudget) {
  MustSucceed(Rs({"study", "create", "--spec", Example("branin_ego.toml")}));
  const RunResult run = Rs({"ego", "run", "branin-ego", "--jobs", "2"});
  MustSucceed(run);
  PgDb db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.ego_run"), 1);
  EXPECT_GE(db.Int("SELECT count(*) FROM main.ego_iteration"), 2);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.evaluation WHERE status IN (0, 1)"), 0);
  EXPECT_GE(db.Int("SELECT count(*) FROM main.evaluation WHERE status = 2"), 13);
  const RunResult status = Rs({"ego", "status", "branin-ego"});
  MustSucceed(status);
}

TEST_F(PostgresCli, FitsOptimizationSensitivityParetoExportAndTheStudyLifecycle) {
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  MustSucceed(Rs({"study", "create", "--spec", Example("zdt1.toml")}));
  MustSucceed(Rs({"sample", "branin", "--olh", "30", "--iterations", "2"}));
  MustSucceed(Rs({"sample", "zdt1", "--olh", "30", "--iterations", "2"}));
  MustSucceed(Rs({"worker", "--until-idle", "--jobs", "2", "--quiet"}));
  MustSucceed(Rs({"fit", "branin", "--response", "f", "--surrogate", "kriging"}));
  const RunResult fits = Rs({"fits", "branin"});
  MustSucceed(fits);
  EXPECT_NE(fits.out.find("kriging"), std::string::npos) << fits.out;
  MustSucceed(Rs({"optimize", "branin", "--fit", "1"}));
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  const RunResult run = Rs({"optimize", "branin", "--run", "1"});
  MustSucceed(run);
  MustSucceed(Rs({"gsa", "branin", "--fit", "1"}));
  MustSucceed(Rs({"pareto", "zdt1"}));
  PgDb db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.v_optimization WHERE actual IS NOT NULL"), 1);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.v_sensitivity"), 2);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.pareto_set"), 1);
  const std::string csv = dir_.File("branin.csv");
  MustSucceed(Rs({"export", "branin", "--csv", csv}));
  EXPECT_EQ(LineCount(Slurp(csv)), 32);  // the header, 30 samples and the optimum
  MustSucceed(Rs({"cancel", "zdt1"}));
  MustSucceed(Rs({"retry", "zdt1"}));
  MustSucceed(Rs({"study", "rename", "zdt1", "zdt1.renamed"}));
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.v_evaluations_zdt1_renamed"), 30);
  MustSucceed(Rs({"study", "delete", "zdt1.renamed", "--yes"}));
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.study"), 1);
  EXPECT_EQ(db.Int("SELECT count(*) FROM main.v_evaluations"), 31);
  const RunResult backup = Rs({"db", "backup", dir_.File("copy.db")});
  EXPECT_EQ(backup.exit_code, 1);
  EXPECT_NE(backup.err.find("pg_dump"), std::string::npos) << backup.err;
}

}  // namespace
}  // namespace rotorstudy::testing
