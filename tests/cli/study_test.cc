// `study create|list|show`, spec errors and usage errors, by running the real binary.
#include <gtest/gtest.h>

#include "tests/cli/cli_fixture.h"

namespace rotorstudy::testing {

class StudyCli : public CliTest {};

TEST_F(StudyCli, CreateListShow) {
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  const RunResult list = Rs({"study", "list", "--json"});
  MustSucceed(list);
  EXPECT_NE(list.out.find("\"study\": \"branin\""), std::string::npos) << list.out;
  const RunResult show = Rs({"study", "show", "branin"});
  MustSucceed(show);
  EXPECT_NE(show.out.find("x1"), std::string::npos);
  EXPECT_NE(show.out.find("objective"), std::string::npos);
  Db db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM design_variable"), 2);
  EXPECT_EQ(db.Text("SELECT role FROM study_output WHERE name = 'f'"), "objective");
}

TEST_F(StudyCli, CreateTwiceIsRefused) {
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  const RunResult again = Rs({"study", "create", "--spec", Example("branin.toml")});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("already exists"), std::string::npos);
  EXPECT_EQ(LineCount(again.err), 1);
}

struct BadSpec {
  const char* text;
  const char* expected;  // in the one-line message
};

TEST_F(StudyCli, MalformedSpecsGiveOneLineNamingFileLineAndField) {
  const std::vector<BadSpec> cases = {
      {"[study]\nname = \"a\"\nseed = 1\n[problem]\nkind = \"benchmark\"\nfunction = \"nope\"\n",
       "nope"},
      {"[study]\nname = \"a\"\nseed = 1\n[problem]\nkind = \"benchmark\"\nfuncton = \"branin\"\n",
       "bad.toml:6: problem.functon: unknown key (did you mean 'function'?)"},
      {"[study]\nname = \"a\"\n[problem]\nkind = \"benchmark\"\nfunction = \"branin\"\n",
       "study.seed: is required"},
      {"[study]\nname = \"a\"\nseed = 1\n[problem\nkind = 1\n", "bad.toml:4: TOML syntax"},
      {"[study]\nname = \"a b\"\nseed = 1\n[problem]\nkind = \"benchmark\"\nfunction = "
       "\"branin\"\n",
       "bad.toml:2: study.name"},
      {"[study]\nname = \"c\"\nseed = 1\n[problem]\nkind = \"command\"\nargv = [\"x\"]\n"
       "[[design_variables]]\nname = \"t\"\nlower = 2.0\nupper = 1.0\n[[outputs]]\nname = \"y\"\n",
       "bad.toml:10: design_variables[0].upper: upper = 1 - is not above lower = 2 -"},
      {"[study]\nname = \"a\"\nseed = 1\n[problem]\nkind = \"benchmark\"\nfunction = "
       "\"branin\"\nobjectives = [\"j_v\"]\n",
       "'j_v' is not an output"},
  };
  for (const auto& c : cases) {
    const std::string path = WriteFile("bad.toml", c.text);
    const RunResult r = Rs({"study", "create", "--spec", path});
    EXPECT_EQ(r.exit_code, 1) << c.text;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos)
        << "expected '" << c.expected << "' in: " << r.err;
  }
  // Nothing was written: the file may not even exist, and if it does it has no study.
  if (std::filesystem::exists(db_)) {
    Db db(db_);
    EXPECT_EQ(db.Int("SELECT count(*) FROM study"), 0);
  }
}

TEST_F(StudyCli, UnknownStudySuggestsTheClosestName) {
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  const RunResult r = Rs({"study", "show", "brannin"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("did you mean 'branin'"), std::string::npos) << r.err;
  EXPECT_EQ(LineCount(r.err), 1);
}

TEST_F(StudyCli, UsageErrorsExitWithTwo) {
  const RunResult unknown = Rs({"stduy", "list"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("did you mean 'study'"), std::string::npos);
  const RunResult missing = Rs({"sample", "branin"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(LineCount(missing.err), 1);
  const RunResult bad_number = Rs({"sample", "branin", "--olh", "many"});
  EXPECT_EQ(bad_number.exit_code, 2);
  const RunResult help = Rs({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("worker"), std::string::npos);
}

TEST_F(StudyCli, NewerDatabaseIsRefusedAndLeftAlone) {
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  {
    Db db(db_);
    db.Exec("PRAGMA user_version = 999");
  }
  const RunResult r = Rs({"study", "list"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("newer than this rotorstudy"), std::string::npos) << r.err;
  const RunResult upgrade = Rs({"db", "upgrade"});
  EXPECT_EQ(upgrade.exit_code, 1);
  Db db(db_);
  EXPECT_EQ(db.Int("PRAGMA user_version"), 999);
}

TEST_F(StudyCli, DbUpgradeOnACurrentDatabaseSaysSo) {
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  const RunResult r = Rs({"db", "upgrade"});
  MustSucceed(r);
  EXPECT_NE(r.out.find("is current"), std::string::npos);
}

TEST_F(StudyCli, DatabasePathComesFromTheEnvironment) {
  const std::string other = dir_.File("from_env.db");
  const RunResult r = RunBinary({"study", "create", "--spec", Example("branin.toml")},
                                {{"ROTORSTUDY_DB", other}}, dir_.path());
  MustSucceed(r);
  Db db(other);
  EXPECT_EQ(db.Int("SELECT count(*) FROM study"), 1);
}

TEST_F(StudyCli, EveryExampleSpecCreatesAStudy) {
  int created = 0;
  for (const char* dir : {"examples/benchmarks", "examples/rotor"}) {
    for (const auto& entry : std::filesystem::directory_iterator(SourceDir() + "/" + dir)) {
      if (entry.path().extension() != ".toml") continue;
      const RunResult r = Rs({"study", "create", "--spec", entry.path().string()});
      EXPECT_EQ(r.exit_code, 0) << entry.path() << ": " << r.err;
      ++created;
    }
  }
  EXPECT_GE(created, 12);
  EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM study"), created);
}

}  // namespace rotorstudy::testing
