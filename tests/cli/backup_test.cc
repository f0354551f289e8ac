// `rotorstudy db backup FILE`: a consistent copy of a live database (workers writing while it
// runs), never over the source or an existing file without --force, whole or not at all.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/cli/limits_fixture.h"

namespace rotorstudy::testing {

class BackupCli : public LimitsCli {
 protected:
  void Study(int n) {
    MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
    MustSucceed(Rs({"sample", "branin", "--olh", std::to_string(n), "--iterations", "2"}));
  }
  // The copy is a sound database whose counts are one consistent snapshot; returns its done count.
  long long ExpectConsistentCopy(const std::string& copy, int n) {
    Db db(copy);
    EXPECT_EQ(db.IntegrityCheck(), "ok");
    EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation"), n);
    const long long done = db.Int("SELECT count(*) FROM evaluation WHERE status = 2");
    // Every done evaluation has its result, and every result belongs to a done evaluation.
    EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation e LEFT JOIN result r USING (result_id) "
                     "WHERE e.status = 2 AND r.result_id IS NULL"),
              0);
    EXPECT_EQ(db.Int("SELECT count(*) FROM result"), done);
    EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation WHERE status <> 2 AND result_id IS NOT NULL"),
              0);
    EXPECT_EQ(db.Int("SELECT count(*) FROM v_evaluations_branin WHERE status = 'done'"), done);
    const RunResult status = RunBinary({"--db", copy, "status", "branin", "--json"});
    EXPECT_EQ(status.exit_code, 0) << status.err;
    EXPECT_EQ(nlohmann::json::parse(status.out).value("done", -1LL), done) << status.out;
    return done;
  }
};

TEST_F(BackupCli, CopiesALiveDatabaseWhileWorkersWrite) {
  const int n = 3000;
  Study(n);
  const pid_t workers =
      Spawn({"worker", "--until-idle", "--quiet", "--jobs", "2"}, dir_.File("workers.err"));
  // Start copying once the workers are under way, and keep copying until they finish.
  while (Db(db_).Int("SELECT count(*) FROM evaluation WHERE status = 2") == 0 &&
         Wait(workers, false) < 0) {
    usleep(10000);
  }
  int copies = 0, mid_run = 0, exit_code = -1;
  while (exit_code < 0) {
    const std::string copy = dir_.File(fmt::format("copy{}.db", copies++));
    const RunResult r = Rs({"db", "backup", copy});
    if (r.exit_code != 0) {
      ADD_FAILURE() << r.err;
      exit_code = Wait(workers);
      break;
    }
    EXPECT_NE(r.out.find(fmt::format("{} evaluations", n)), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(copy), std::string::npos) << r.out;
    exit_code = Wait(workers, false);
    const long long done = ExpectConsistentCopy(copy, n);
    if (done > 0 && done < n) ++mid_run;
  }
  EXPECT_EQ(exit_code, 0) << Slurp(dir_.File("workers.err"));
  EXPECT_EQ(Slurp(dir_.File("workers.err")), "");
  EXPECT_GE(mid_run, 1) << "no copy was taken while the workers wrote (" << copies << " copies)";
  EXPECT_EQ(FilesContaining(".partial"), std::vector<std::string>{});
  // A copy after the end has everything; the copy is a working database of its own.
  const std::string last = dir_.File("last.db");
  MustSucceed(Rs({"db", "backup", last}));
  EXPECT_EQ(ExpectConsistentCopy(last, n), n);
  MustSucceed(RunBinary({"--db", last, "sample", "branin", "--olh", "5", "--iterations", "2"}));
  MustSucceed(RunBinary({"--db", last, "worker", "--until-idle", "--quiet"}));
  EXPECT_EQ(Db(last).Int("SELECT count(*) FROM evaluation WHERE status = 2"), n + 5);
  EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM evaluation"), n);
}

TEST_F(BackupCli, RefusesTheSourceAndExistingFilesUnlessForced) {
  Study(10);
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  std::filesystem::create_symlink(db_, dir_.File("link.db"));
  for (const std::string& target :
       {db_, std::string("study.db"), std::string("./study.db"), dir_.File("link.db"), db_ + "-wal",
        db_ + "-shm", std::string("study.db-journal")}) {
    for (const bool force : {false, true}) {
      std::vector<std::string> args = {"db", "backup", target};
      if (force) args.push_back("--force");
      const RunResult r = Rs(args);
      EXPECT_EQ(r.exit_code, 1) << target;
      EXPECT_EQ(LineCount(r.err), 1) << r.err;
      EXPECT_NE(r.err.find("refusing to write"), std::string::npos) << target << ": " << r.err;
    }
  }
  EXPECT_TRUE(std::filesystem::is_symlink(dir_.File("link.db")));
  EXPECT_EQ(Db(db_).IntegrityCheck(), "ok");
  EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM result"), 10);

  const std::string existing = WriteFile("existing.db", "not a database\n");
  const RunResult refused = Rs({"db", "backup", existing});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_EQ(LineCount(refused.err), 1) << refused.err;
  EXPECT_NE(refused.err.find("--force"), std::string::npos) << refused.err;
  EXPECT_EQ(Slurp(existing), "not a database\n");
  MustSucceed(Rs({"db", "backup", existing, "--force"}));
  EXPECT_EQ(ExpectConsistentCopy(existing, 10), 10);

  // A target that cannot be written leaves nothing behind.
  const RunResult missing = Rs({"db", "backup", dir_.File("no/such/dir/copy.db")});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(LineCount(missing.err), 1) << missing.err;
  EXPECT_EQ(FilesContaining(".partial"), std::vector<std::string>{});
}

TEST_F(BackupCli, ABackupPastTheFileSizeLimitLeavesNothing) {
  Study(300);
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  const RunResult r = RsLimited({"--fsize=65536"}, {"db", "backup", "copy.db"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("file size limit"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_.File("copy.db")));
  EXPECT_EQ(FilesContaining(".partial"), std::vector<std::string>{});
  EXPECT_EQ(Db(db_).IntegrityCheck(), "ok");
  MustSucceed(Rs({"db", "backup", "copy.db"}));
  EXPECT_EQ(ExpectConsistentCopy(dir_.File("copy.db"), 300), 300);
}

}  // namespace rotorstudy::testing
