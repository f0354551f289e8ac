// Names that SQLite would confuse, and studies wider than SQLite's views can hold, are refused at
// `study create` with one line, and the other studies of the file keep working. Real binary.
#include <gtest/gtest.h>

#include "tests/cli/cli_fixture.h"

namespace rotorstudy::testing {
namespace {

// A command study with the given variable and output names; the first output is the objective,
// the `constraints` after it are margins.
std::string CommandSpec(const std::string& name, const std::vector<std::string>& variables,
                        const std::vector<std::string>& outputs, std::size_t constraints = 0) {
  std::string text = fmt::format(
      "[study]\nname = \"{}\"\nseed = 1\n[problem]\nkind = \"command\"\nargv = [\"true\"]\n", name);
  if (constraints > 0) {
    text += "constraints = [";
    for (std::size_t i = 0; i < constraints; ++i) {
      text += fmt::format("{}\"{}\"", i ? ", " : "", outputs[i + 1]);
    }
    text += "]\n";
  }
  for (const auto& v : variables) {
    text += fmt::format("[[design_variables]]\nname = \"{}\"\nlower = 0.0\nupper = 1.0\n", v);
  }
  for (const auto& o : outputs) text += fmt::format("[[outputs]]\nname = \"{}\"\n", o);
  return text;
}

std::vector<std::string> Names(const std::string& prefix, std::size_t n) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < n; ++i) names.push_back(fmt::format("{}{}", prefix, i));
  return names;
}

class NamesCli : public CliTest {
 protected:
  RunResult Create(const std::string& file, const std::string& text) {
    return Rs({"study", "create", "--spec", WriteFile(file, text)});
  }
  void ExpectRefused(const RunResult& r, const std::vector<std::string>& expected) {
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    for (const auto& e : expected) {
      EXPECT_NE(r.err.find(e), std::string::npos) << "expected '" << e << "' in: " << r.err;
    }
  }
  // The first study, its query and the global views still answer.
  void ExpectFileStillWorks(long long studies) {
    const RunResult q = Rs({"query", "branin", "SELECT count(*) AS n FROM v_evaluations", "--csv"});
    MustSucceed(q);
    EXPECT_EQ(q.out, "n\n4\n");
    MustSucceed(Rs({"status", "branin"}));
    MustSucceed(Rs({"export", "branin", "--csv", dir_.File("branin.csv")}));
    Db db(db_);
    EXPECT_EQ(db.Int("SELECT count(*) FROM study"), studies);
    EXPECT_EQ(db.Int("SELECT count(*) FROM v_evaluations WHERE study = 'branin'"), 4);
    EXPECT_EQ(db.Int("SELECT count(*) FROM v_best WHERE study = 'branin'"), 0);
  }
  void SetUp() override {
    MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
    MustSucceed(Rs({"sample", "branin", "--olh", "4"}));
  }
};

TEST_F(NamesCli, NamesThatDifferOnlyInCaseAreRefusedNamingBoth) {
  ExpectRefused(Create("a.toml", CommandSpec("a", {"x1", "X1"}, {"y"})),
                {"a.toml:", "'X1' and 'x1'", "differ only in case"});
  ExpectRefused(Create("b.toml", CommandSpec("b", {"t"}, {"Cost", "cost"})),
                {"b.toml:", "'cost' and 'Cost'", "differ only in case"});
  ExpectRefused(Create("c.toml", CommandSpec("c", {"Speed"}, {"speed"})),
                {"c.toml:", "'speed' and 'Speed'", "design_variables[0].name"});
  ExpectRefused(Create("d.toml", CommandSpec("d", {"t"}, {"t"})), {"'t' is declared twice"});
  // Reserved view columns, in any case.
  ExpectRefused(Create("e.toml", CommandSpec("e", {"Status"}, {"y"})),
                {"design variable 'Status'", "reserved column name 'status'"});
  ExpectRefused(Create("f.toml", CommandSpec("f", {"t"}, {"FEASIBLE"})),
                {"output 'FEASIBLE'", "reserved column name 'feasible'"});
  // Study names that would give the same view names.
  ExpectRefused(Rs({"study", "create", "--spec",
                    WriteFile("g.toml",
                              "[study]\nname = \"Branin\"\nseed = 1\n[problem]\nkind = "
                              "\"benchmark\"\nfunction = \"branin\"\n")}),
                {"'Branin'", "study 'branin'"});
  MustSucceed(Create("h.toml", CommandSpec("m.n", {"t"}, {"y"})));
  ExpectRefused(Create("i.toml", CommandSpec("M-n", {"t"}, {"y"})), {"'M-n'", "study 'm.n'"});
  ExpectFileStillWorks(2);
}

TEST_F(NamesCli, StudiesWhoseNamesDifferInCaseShareOneGlobalColumn) {
  // branin has x1, x2 and f; another study's X1 and F are the same columns of v_evaluations.
  MustSucceed(Create("other.toml", CommandSpec("other", {"X1"}, {"F"})));
  MustSucceed(Rs({"enqueue", "other", "--point", "0.5"}));
  Db db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM pragma_table_info('v_evaluations') WHERE lower(name) = "
                   "'x1'"),
            1);
  EXPECT_EQ(db.Int("SELECT count(*) FROM v_evaluations WHERE study = 'other' AND x1 = 0.5"), 1);
  EXPECT_EQ(db.Int("SELECT count(*) FROM v_evaluations WHERE study = 'branin' AND x1 IS NOT NULL"),
            4);
  const RunResult q = Rs({"query", "other", "SELECT X1 FROM v_evaluations", "--csv"});
  MustSucceed(q);
  EXPECT_EQ(q.out, "X1\n0.5\n");
  ExpectFileStillWorks(2);
}

TEST_F(NamesCli, AStudyWiderThanItsViewsIsRefusedAndTheFileKeepsWorking) {
  // v_best_<study> has 20 fixed columns: 1544 variables and outputs fit (1564 = 1664 - 100, the
  // smaller backend's limit, PostgreSQL's select list, also on SQLite).
  ExpectRefused(Create("wide.toml", CommandSpec("wide", Names("a", 1544), {"y"})),
                {"study 'wide' has 1544 design variables and 1 outputs", "1565 columns",
                 "at most 1544 variables and outputs"});
  ExpectFileStillWorks(1);
  ExpectRefused(Create("wider.toml", CommandSpec("wider", Names("a", 2500), {"y"})),
                {"2521 columns"});
  ExpectFileStillWorks(1);

  // Each fits alone, but the global views hold the union of every study's names.
  MustSucceed(Create("w1.toml", CommandSpec("w1", Names("a", 1000), {"y"})));
  ExpectRefused(Create("w2.toml", CommandSpec("w2", Names("b", 900), {"z"})),
                {"study 'w2' would widen the global views", "more than the 1564"});
  // The same names as w1 add nothing to the union.
  MustSucceed(Create("w3.toml", CommandSpec("w3", Names("a", 1000), {"y"})));
  ExpectFileStillWorks(3);
  const RunResult q =
      Rs({"query", "w1", "SELECT count(*) AS n FROM pragma_table_info('v_evaluations')", "--csv"});
  MustSucceed(q);
  EXPECT_EQ(q.out, "n\n1019\n");
}

// PostgreSQL's 63-byte identifiers, enforced on SQLite too (docs/schema.md, "Names and
// identifiers"): a name of 63 bytes is taken, of 64 refused, and so is a study name whose view
// name (v_evaluations_<name>) would be longer.
TEST_F(NamesCli, IdentifiersLongerThanSixtyThreeBytesAreRefusedOnEitherBackend) {
  const std::string longest(63, 'v');
  MustSucceed(Create("ok.toml", CommandSpec("ok", {longest}, {"y"})));
  ExpectRefused(Create("long.toml", CommandSpec("long", {longest + "w"}, {"y"})),
                {"the name '" + longest + "w' is 64 bytes, longer than the 63 bytes"});
  ExpectRefused(Create("out.toml", CommandSpec("out", {"t"}, {std::string(64, 'o')})),
                {"is 64 bytes"});
  // v_evaluations_ is 14 bytes: a study name of 50 bytes makes a 64-byte view name.
  const std::string study(50, 's');
  ExpectRefused(Create("study.toml", CommandSpec(study, {"t"}, {"y"})),
                {"the name 'v_evaluations_" + study + "' is 64 bytes"});
  MustSucceed(Create("study49.toml", CommandSpec(study.substr(1), {"t"}, {"y"})));
  ExpectFileStillWorks(3);
}

TEST_F(NamesCli, TooManyConstraintsAreRefusedAndTheFileKeepsWorking) {
  std::vector<std::string> outputs = Names("g", 451);
  outputs.insert(outputs.begin(), "j");
  ExpectRefused(Create("deep.toml", CommandSpec("deep", {"t"}, outputs, 451)),
                {"study 'deep' has 451 constraints", "at most 450"});
  ExpectFileStillWorks(1);
  outputs.pop_back();
  MustSucceed(Create("ok.toml", CommandSpec("ok", {"t"}, outputs, 450)));
  MustSucceed(Rs({"enqueue", "ok", "--point", "0.5"}));
  const RunResult q = Rs({"query", "ok", "SELECT count(*) AS n FROM v_best", "--csv"});
  MustSucceed(q);
  ExpectFileStillWorks(2);
}

}  // namespace
}  // namespace rotorstudy::testing
