// Atomicity by fault injection (the SQLite way): fail, or crash the process, at the k-th
// statement of each store operation, for every k. Afterwards the database is whole
// (integrity_check ok, no dangling rows), the operation took effect entirely or not at all, and a
// normal worker completes every evaluation exactly once.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/cli/cli_fixture.h"

namespace rotorstudy::testing {

class FaultCli : public CliTest {
 protected:
  static constexpr int kMaxStatements = 400;

  // The database is consistent: nothing half-written.
  void ExpectWhole(const std::string& context) {
    Db db(db_);
    EXPECT_EQ(db.IntegrityCheck(), "ok") << context;
    EXPECT_EQ(db.Int("SELECT count(*) FROM pragma_foreign_key_check"), 0) << context;
    EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation e LEFT JOIN result r USING (result_id) "
                     "WHERE e.status = 2 AND (r.result_id IS NULL OR r.status <> 'ok')"),
              0)
        << context << ": done without an ok result";
    EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation WHERE status = 0 AND result_id IS NOT NULL"),
              0)
        << context;
    EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation WHERE status = 1 AND (claim_token IS NULL "
                     "OR lease_expires_at IS NULL)"),
              0)
        << context << ": running without a lease";
    EXPECT_EQ(db.Int("SELECT count(*) FROM result r WHERE NOT EXISTS (SELECT 1 FROM evaluation e "
                     "WHERE e.evaluation_id = r.evaluation_id)"),
              0)
        << context << ": result without its evaluation";
    EXPECT_EQ(db.Int("SELECT count(*) FROM sample s WHERE size <> (SELECT count(*) FROM "
                     "sample_point p WHERE p.sample_id = s.sample_id)"),
              0)
        << context << ": partial sample";
  }

  // Every evaluation ends done exactly once after normal workers run.
  void ExpectRecovers(const std::string& context) {
    MustSucceed(Rs({"worker", "--until-idle", "--quiet", "--lease", "1"}));
    Db db(db_);
    EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation WHERE status <> 2"), 0) << context;
    EXPECT_EQ(db.Int("SELECT count(*) FROM result"), db.Int("SELECT count(*) FROM evaluation"))
        << context;
  }

  void MakeTemplate(const std::string& path) {
    const std::string saved = db_;
    db_ = path;
    MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
    MustSucceed(Rs({"enqueue", "branin", "--point", "1,2", "--point", "3,4", "--point", "5,6"}));
    Db(db_).Exec("PRAGMA wal_checkpoint(TRUNCATE)");
    db_ = saved;
  }

  void FreshCopy(const std::string& template_path) {
    for (const char* suffix : {"", "-wal", "-shm"}) {
      std::filesystem::remove(db_ + suffix);
    }
    std::filesystem::copy_file(template_path, db_);
  }
};

TEST_F(FaultCli, ClaimAndWriteBackSurviveAFaultAtEveryStatement) {
  const std::string template_db = dir_.File("template.db");
  MakeTemplate(template_db);
  for (const char* operation : {"claim", "write-back"}) {
    for (const char* mode : {"error", "crash"}) {
      bool completed = false;
      for (int k = 1; k <= kMaxStatements && !completed; ++k) {
        const std::string context = fmt::format("{}:{}:{}", operation, k, mode);
        FreshCopy(template_db);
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
        ExpectWhole(context);
        ExpectRecovers(context);
      }
      EXPECT_TRUE(completed) << operation << " never completed within " << kMaxStatements;
    }
  }
}

// Each migration is its own transaction: a fault leaves the file at the last whole version, and
// `db upgrade` then yields exactly the schema of a file that never saw a fault.
TEST_F(FaultCli, EveryMigrationIsAllOrNothing) {
  const std::string reference = dir_.File("reference.db");
  // Only `study create` makes a file; `db upgrade` gives an empty one the whole schema.
  std::ofstream(reference).close();
  MustSucceed(RunBinary({"--db", reference, "db", "upgrade"}, {}, dir_.path()));
  const std::string schema_sql =
      "SELECT group_concat(type || ':' || name || ':' || coalesce(sql, ''), char(10)) FROM (SELECT "
      "* FROM sqlite_schema ORDER BY type, name)";
  const std::string expected = Db(reference).Text(schema_sql);
  const long long latest = Db(reference).Int("PRAGMA user_version");
  for (const char* mode : {"error", "crash"}) {
    bool completed = false;
    for (int k = 1; k <= kMaxStatements && !completed; ++k) {
      const std::string context = fmt::format("migrate:{}:{}", k, mode);
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db_ + suffix);
      std::ofstream(db_).close();
      const RunResult faulty = Rs({"db", "upgrade"}, {{"ROTORSTUDY_FAULT", context}});
      completed = faulty.exit_code == 0;
      {
        Db db(db_);
        EXPECT_EQ(db.IntegrityCheck(), "ok") << context;
        const long long version = db.Int("PRAGMA user_version");
        EXPECT_LE(version, latest) << context;
        if (completed) {
          EXPECT_EQ(version, latest) << context;
        }
        // A file left at version 0 has nothing of ours in it.
        if (version == 0) {
          EXPECT_EQ(db.Int("SELECT count(*) FROM sqlite_schema"), 0) << context;
        }
      }
      MustSucceed(Rs({"db", "upgrade"}));
      EXPECT_EQ(Db(db_).Text(schema_sql), expected) << context;
      MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
    }
    EXPECT_TRUE(completed) << mode;
  }
}

TEST_F(FaultCli, EnqueueSampleAndCreateAreAllOrNothing) {
  const std::string template_db = dir_.File("template.db");
  MakeTemplate(template_db);
  struct Case {
    const char* operation;
    std::vector<std::string> args;
  };
  const std::vector<Case> cases = {
      {"enqueue", {"enqueue", "branin", "--point", "7,8", "--point", "9,10"}},
      {"sample", {"sample", "branin", "--olh", "2", "--iterations", "1"}},
      {"create-study", {"study", "create", "--spec", Example("hartmann6.toml")}},
  };
  for (const auto& c : cases) {
    for (const char* mode : {"error", "crash"}) {
      bool completed = false;
      for (int k = 1; k <= kMaxStatements && !completed; ++k) {
        const std::string context = fmt::format("{}:{}:{}", c.operation, k, mode);
        FreshCopy(template_db);
        const RunResult faulty = Rs(c.args, {{"ROTORSTUDY_FAULT", context}});
        completed = faulty.exit_code == 0;
        ExpectWhole(context);
        Db db(db_);
        const long long evaluations = db.Int("SELECT count(*) FROM evaluation");
        const long long studies = db.Int("SELECT count(*) FROM study");
        if (completed) {
          EXPECT_TRUE(evaluations > 3 || studies == 2) << context;
        } else {
          EXPECT_EQ(evaluations, 3) << context;
          EXPECT_EQ(studies, 1) << context;
          EXPECT_EQ(db.Int("SELECT count(*) FROM sample"), 0) << context;
        }
      }
      EXPECT_TRUE(completed) << c.operation << " " << mode;
    }
  }
}

}  // namespace rotorstudy::testing
