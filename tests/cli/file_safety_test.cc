// Files the CLI writes next to the database: an export never lands on the database or its
// -wal/-shm/-journal files (however the path is spelled), and a full disk or a file size limit
// ends a worker or an export with one clear line, losing nothing and leaving no partial file.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include "tests/cli/limits_fixture.h"

namespace rotorstudy::testing {

class FileSafetyCli : public LimitsCli {
 protected:
  void Study(int n) {
    MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
    MustSucceed(Rs({"sample", "branin", "--olh", std::to_string(n), "--iterations", "2"}));
  }
  // Every evaluation is queued or done with its result, or running under a lease that will
  // expire (at most `running`, those a worker said it could not give back); none failed.
  void ExpectNothingLost(int n, int running = 0) {
    Db db(db_);
    EXPECT_EQ(db.IntegrityCheck(), "ok");
    EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation"), n);
    EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation WHERE status NOT IN (0, 1, 2)"), 0)
        << db.Column("SELECT status || ' ' || coalesce(error, '') FROM evaluation");
    EXPECT_LE(db.Int("SELECT count(*) FROM evaluation WHERE status = 1 AND lease_expires_at IS "
                     "NOT NULL AND result_id IS NULL"),
              running);
    EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation WHERE status = 1 AND lease_expires_at IS "
                     "NULL"),
              0);
    EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation WHERE status = 2 AND result_id IS NULL"), 0);
    EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation WHERE status = 0 AND result_id IS NOT NULL"),
              0);
  }
};

TEST_F(FileSafetyCli, ExportOntoTheDatabaseOrItsCompanionFilesIsRefused) {
  Study(8);
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  std::filesystem::create_symlink(db_, dir_.File("link.db"));
  std::filesystem::create_symlink(db_ + "-wal", dir_.File("link.wal"));
  const std::string dir_name = std::filesystem::path(dir_.path()).filename().string();
  const std::vector<std::string> targets = {
      db_,  // the same path
      "study.db",
      "./study.db",
      "../" + dir_name + "/study.db",  // relative paths (the binary runs in the scratch dir)
      dir_.File("link.db"),            // a symlink to the database
      db_ + "-wal",
      db_ + "-shm",
      "study.db-journal",
      "./study.db-wal",
      dir_.File("link.wal"),  // a symlink to the write-ahead log
  };
  for (int open_reader = 0; open_reader < 2; ++open_reader) {
    // With a reader open the -wal and -shm files exist (compared by device and inode); without
    // one they may not (compared by canonical path).
    std::optional<Db> reader;
    if (open_reader) {
      reader.emplace(db_);
      reader->Int("SELECT count(*) FROM evaluation");
    }
    for (const std::string& target : targets) {
      for (const char* format : {"--csv", "--json"}) {
        const RunResult r = Rs({"export", "branin", format, target});
        EXPECT_EQ(r.exit_code, 1) << target << " " << format << ": " << r.out;
        EXPECT_EQ(LineCount(r.err), 1) << r.err;
        EXPECT_NE(r.err.find("refusing to write"), std::string::npos) << target << ": " << r.err;
      }
    }
    reader.reset();
    Db db(db_);
    EXPECT_EQ(db.IntegrityCheck(), "ok");
    EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation WHERE status = 2"), 8);
    EXPECT_TRUE(std::filesystem::is_symlink(dir_.File("link.db")));
    EXPECT_TRUE(std::filesystem::is_symlink(dir_.File("link.wal")));
    EXPECT_EQ(FilesContaining(".partial"), std::vector<std::string>{});
  }
  MustSucceed(Rs({"status", "branin"}));
  // An ordinary file next to it is still fine.
  MustSucceed(Rs({"export", "branin", "--csv", "study.csv"}));
  EXPECT_EQ(LineCount(Slurp(dir_.File("study.csv"))), 9);
}

TEST_F(FileSafetyCli, AnExportPastTheFileSizeLimitFailsCleanly) {
  Study(400);
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  for (const char* format : {"--csv", "--json"}) {
    const RunResult r = RsLimited({"--fsize=65536"}, {"export", "branin", format, "out.data"});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("out.data"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir_.File("out.data")));
    EXPECT_EQ(FilesContaining(".partial"), std::vector<std::string>{});
  }
  ExpectNothingLost(400);
  MustSucceed(Rs({"export", "branin", "--csv", "out.data"}));
  EXPECT_EQ(LineCount(Slurp(dir_.File("out.data"))), 401);
}

// The limit is hit at different points of the claim / evaluate / write-back cycle depending on its
// size (creating the -shm file, a claim, a write-back, a checkpoint); each ends the same way.
TEST_F(FileSafetyCli, AWorkerPastTheFileSizeLimitStopsWithOneLineAndLosesNothing) {
  Study(60);
  long long done_before = 0;
  int leased = 0;  // claims left to their leases so far
  for (const char* limit : {"16384", "40000", "70000", "150000", "300000"}) {
    for (const char* jobs : {"1", "2"}) {
      const RunResult r = RsLimited({std::string("--fsize=") + limit},
                                    {"worker", "--until-idle", "--quiet", "--jobs", jobs});
      SCOPED_TRACE(fmt::format("limit {} jobs {}", limit, jobs));
      if (r.exit_code == 0) continue;  // everything fit under the limit
      EXPECT_EQ(r.exit_code, 1) << r.err;
      // One line per claimer that hit the limit, each naming the database and the cause.
      EXPECT_GE(LineCount(r.err), 1) << r.err;
      EXPECT_LE(LineCount(r.err), std::stoi(jobs)) << r.err;
      std::istringstream lines(r.err);
      for (std::string line; std::getline(lines, line);) {
        EXPECT_NE(line.find("rotorstudy: error: "), std::string::npos) << line;
        EXPECT_NE(line.find(db_), std::string::npos) << line;
        EXPECT_NE(line.find("file size limit"), std::string::npos) << line;
        // A claimer names each claim of its batch that it could not give back.
        for (std::size_t at = line.find("when its lease expires"); at != std::string::npos;
             at = line.find("when its lease expires", at + 1)) {
          ++leased;
        }
      }
      ExpectNothingLost(60, leased);
      const long long done = Db(db_).Int("SELECT count(*) FROM evaluation WHERE status = 2");
      EXPECT_GE(done, done_before);
      done_before = done;
    }
  }
  EXPECT_LT(done_before, 60) << "the limits never bit";
  // Time passes: the leases of claims that could not be given back run out (rather than wait
  // the 60 s here). With the limit lifted the same queue completes.
  Db(db_).Exec("UPDATE evaluation SET lease_expires_at = 0 WHERE status = 1");
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  ExpectNothingLost(60);
  Db db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation WHERE status = 2"), 60);
  EXPECT_EQ(db.Int("SELECT count(*) FROM result"), 60);
  MustSucceed(Rs({"status", "branin"}));
}

// A real ENOSPC, on a tiny tmpfs (only where this process may mount one).
TEST_F(FileSafetyCli, AWorkerOnAFullFileSystemStopsWithOneLineAndLosesNothing) {
  const std::string mount_point = dir_.File("tiny");
  std::filesystem::create_directory(mount_point);
  if (mount("tmpfs", mount_point.c_str(), "tmpfs", 0, "size=16m") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here";
  }
  struct Unmount {
    std::string path;
    ~Unmount() { umount2(path.c_str(), MNT_DETACH); }
  } unmount{mount_point};
  db_ = mount_point + "/study.db";
  Study(300);
  // Fill the file system up to `spare` bytes: none (the first write fails, creating the -shm
  // file) and a little (the claims and write-backs fill the rest).
  for (const std::uintmax_t spare : {std::uintmax_t{0}, std::uintmax_t{200000}}) {
    {
      std::ofstream filler(mount_point + "/filler", std::ios::binary);
      const std::string block(4096, 'x');
      while (std::filesystem::space(mount_point).available > spare + block.size() &&
             filler.write(block.data(), block.size())) {
        filler.flush();
      }
    }
    const RunResult r = Rs({"worker", "--until-idle", "--quiet"});
    SCOPED_TRACE(fmt::format("{} bytes spare", spare));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(db_), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("the file system is full"), std::string::npos) << r.err;
    // (Reading needs room for a -shm file, so make some before looking.)
    std::filesystem::remove(mount_point + "/filler");
    ExpectNothingLost(300, r.err.find("when its lease expires") != std::string::npos ? 1 : 0);
  }
  EXPECT_LT(Db(db_).Int("SELECT count(*) FROM evaluation WHERE status = 2"), 300);
  Db(db_).Exec("UPDATE evaluation SET lease_expires_at = 0 WHERE status = 1");
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  ExpectNothingLost(300);
  EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM evaluation WHERE status = 2"), 300);
}

}  // namespace rotorstudy::testing
