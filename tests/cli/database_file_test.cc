// The database file is never created, overwritten or replaced by accident: an empty --db or
// ROTORSTUDY_DB is refused, only `study create` makes a file, and no read command turns an empty
// file into a database. Runs the real binary.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/cli/cli_fixture.h"

namespace rotorstudy::testing {
namespace {

// Every command that opens a database, with arguments that would be valid on a real study.
struct DbCommand {
  std::vector<std::string> args;
  bool reads_only;
};

std::vector<DbCommand> DatabaseCommands(const std::string& points_csv) {
  return {
      {{"study", "list"}, true},
      {{"study", "show", "branin"}, true},
      {{"status", "branin"}, true},
      {{"query", "branin", "SELECT count(*) FROM v_evaluations"}, true},
      {{"fits", "branin"}, true},
      {{"predict", "branin", "--fit", "1", "--points", points_csv}, true},
      {{"ego", "status", "branin"}, true},
      {{"report", "branin", "--html", "report.html"}, true},
      {{"optimize", "branin"}, true},
      {{"optimize", "branin", "--run", "1"}, true},
      {{"sample", "branin", "--olh", "5"}, false},
      {{"enqueue", "branin", "--point", "0,0"}, false},
      {{"worker", "--until-idle"}, false},
      {{"cancel", "branin"}, false},
      {{"retry", "branin"}, false},
      {{"fit", "branin", "--surrogate", "poly", "--response", "f"}, false},
      {{"pareto", "branin"}, false},
      {{"gsa", "branin", "--fit", "1"}, false},
      {{"ego", "run", "branin", "--jobs", "0"}, false},
      {{"export", "branin", "--csv", "out.csv"}, false},
      {{"db", "upgrade"}, false},
  };
}

std::string Joined(const std::vector<std::string>& args) {
  std::string text;
  for (const auto& a : args) text += (text.empty() ? "" : " ") + a;
  return text;
}

class DatabaseFileCli : public CliTest {
 protected:
  std::vector<std::string> FilesInDir() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir_.path())) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }
};

TEST_F(DatabaseFileCli, EmptyDbFlagIsAUsageErrorForEveryCommand) {
  const std::string csv = WriteFile("points.csv", "x1,x2\n0,0\n");
  const auto before = FilesInDir();
  std::vector<DbCommand> commands = DatabaseCommands(csv);
  commands.push_back({{"study", "create", "--spec", Example("branin.toml")}, false});
  for (const auto& c : commands) {
    std::vector<std::string> args = {"--db", ""};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const RunResult r = RunBinary(args, {}, dir_.path());
    EXPECT_EQ(r.exit_code, 2) << Joined(c.args) << ": " << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("the database path is empty"), std::string::npos) << r.err;
  }
  EXPECT_EQ(FilesInDir(), before) << "a command made a file (the default rotorstudy.db?)";
}

TEST_F(DatabaseFileCli, EmptyEnvironmentVariableIsAUsageErrorNotTheDefaultFile) {
  const std::string csv = WriteFile("points.csv", "x1,x2\n0,0\n");
  const auto before = FilesInDir();
  std::vector<DbCommand> commands = DatabaseCommands(csv);
  commands.push_back({{"study", "create", "--spec", Example("branin.toml")}, false});
  for (const auto& c : commands) {
    const RunResult r = RunBinary(c.args, {{"ROTORSTUDY_DB", ""}}, dir_.path());
    EXPECT_EQ(r.exit_code, 2) << Joined(c.args) << ": " << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("ROTORSTUDY_DB is set but empty"), std::string::npos) << r.err;
  }
  EXPECT_EQ(FilesInDir(), before);
  // An explicit --db still wins over the (empty) environment variable.
  MustSucceed(RunBinary({"--db", db_, "study", "create", "--spec", Example("branin.toml")},
                        {{"ROTORSTUDY_DB", ""}}, dir_.path()));
}

TEST_F(DatabaseFileCli, OnlyStudyCreateMakesAFile) {
  const std::string csv = WriteFile("points.csv", "x1,x2\n0,0\n");
  for (const auto& c : DatabaseCommands(csv)) {
    const RunResult r = Rs(c.args);
    EXPECT_EQ(r.exit_code, 1) << Joined(c.args) << ": " << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("no database at '" + db_ + "'"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(db_)) << Joined(c.args) << " created the file";
    EXPECT_FALSE(std::filesystem::exists(db_ + "-wal")) << Joined(c.args);
  }
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM study"), 1);
}

TEST_F(DatabaseFileCli, ReadCommandsLeaveAnEmptyFileEmpty) {
  const std::string csv = WriteFile("points.csv", "x1,x2\n0,0\n");
  for (const auto& c : DatabaseCommands(csv)) {
    if (!c.reads_only) continue;
    std::ofstream(db_, std::ios::trunc).close();
    const RunResult r = Rs(c.args);
    EXPECT_EQ(r.exit_code, 1) << Joined(c.args) << ": " << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("is empty, not a rotorstudy database"), std::string::npos) << r.err;
    EXPECT_EQ(std::filesystem::file_size(db_), 0u) << Joined(c.args) << " wrote the file";
  }
}

TEST_F(DatabaseFileCli, WriteCommandsInitializeAnEmptyFileAsSqliteWould) {
  std::ofstream(db_, std::ios::trunc).close();
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM study"), 1);

  const std::string other = dir_.File("other.db");
  std::ofstream(other, std::ios::trunc).close();
  const RunResult upgrade = RunBinary({"--db", other, "db", "upgrade"}, {}, dir_.path());
  MustSucceed(upgrade);
  EXPECT_GT(Db(other).Int("PRAGMA user_version"), 0);
}

}  // namespace
}  // namespace rotorstudy::testing
