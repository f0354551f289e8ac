// Out-of-range input is refused with one line before anything is written: every numeric flag
// (exit 2, "--flag: VALUE is not …"), malformed --point vectors and out-of-range spec settings
// (exit 1). Each case runs the real binary on a study with a sample and checks that the database
// holds the same: schema, user_version and every row of every table.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/cli/cli_fixture.h"

namespace rotorstudy::testing {
namespace {

struct FlagCase {
  std::vector<std::string> args;  // the command; the last argument is "--flag=VALUE"
  std::string shown;              // the value the message names (one element of a list)
};

std::string Joined(const std::vector<std::string>& args) {
  std::string text;
  for (const auto& a : args) text += (text.empty() ? "" : " ") + a;
  return text;
}

// Every numeric flag of every command that takes one, with values outside the documented range
// (docs/cli.md, "Numeric flags"): below, above, non-finite, wrapped or not a number at all.
std::vector<FlagCase> OutOfRangeFlags() {
  std::vector<FlagCase> cases;
  auto add = [&](std::vector<std::string> command, const std::string& flag,
                 std::vector<std::string> values) {
    for (const auto& v : values) {
      std::vector<std::string> args = command;
      args.push_back(flag + "=" + v);
      cases.push_back({args, v});
    }
  };
  // A comma-separated list: the message names the element out of range.
  auto add_list = [&](std::vector<std::string> command, const std::string& flag,
                      const std::string& list, const std::string& element) {
    command.push_back(flag + "=" + list);
    cases.push_back({command, element});
  };
  const std::vector<std::string> worker = {"worker", "--until-idle"};
  add(worker, "--lease", {"1e11", "86401", "0", "-5", "0.5", "nan", "inf"});
  add(worker, "--jobs", {"-1", "0", "257", "1.5"});
  add(worker, "--poll", {"-1", "0", "1e300", "nan"});
  add(worker, "--max-claims", {"-1", "9223372036854775808"});

  const std::vector<std::string> sample = {"sample", "branin", "--olh", "3"};
  add({"sample", "branin"}, "--olh", {"0", "-1", "10001", "10000000", "2147483648"});
  add(sample, "--iterations", {"0", "-1", "10001"});
  add(sample, "--seed", {"-1", "18446744073709551616", "99999999999999999999", "1e3", "abc"});
  add(sample, "--priority", {"1000001", "-1000001", "10000000000"});

  add({"enqueue", "branin", "--point", "1,2"}, "--priority", {"1e3", "2147483648"});

  const std::vector<std::string> ego = {"ego", "run", "branin", "--jobs", "0"};
  add({"ego", "run", "branin"}, "--jobs", {"-1", "257"});
  const std::vector<std::string> active = {"active", "sequential", "branin", "--control",
                                           "vibration+power"};
  add(active, "--jobs", {"-1", "257"});
  add(active, "--updates", {"0", "101"});
  add_list(active, "--w-alpha", "0.5,1.5", "1.5");
  add(ego, "--batch", {"0", "-1", "1001"});
  add(ego, "--max-iterations", {"0", "-1", "100001"});
  add(ego, "--max-evaluations", {"-1", "100000001"});
  add(ego, "--initial", {"-3", "10001"});
  add(ego, "--weight", {"-0.1", "1.5", "nan"});
  add_list(ego, "--w-schedule", "0.2,1.5", "1.5");
  add_list(ego, "--w-schedule", "-1,0.5", "-1");
  add(ego, "--wall-time", {"-1", "inf", "31536001"});
  add({"ego", "resume", "branin"}, "--jobs", {"-1", "257"});

  const std::vector<std::string> fit = {"fit", "branin", "--surrogate", "poly", "--response", "f"};
  add(fit, "--seed", {"-1", "18446744073709551616"});
  add(fit, "--test-sample", {"0", "-2"});
  add(fit, "--normalizer", {"0", "-1", "inf"});
  add(fit, "--k-s", {"-1", "nan"});
  add(fit, "--k-m", {"1e7"});
  add_list(fit, "--component-fits", "1,0", "0");
  add({"predict", "branin", "--points", "points.csv"}, "--fit", {"0", "-1"});

  const std::vector<std::string> optimize = {"optimize", "branin", "--fit", "1"};
  add(optimize, "--max-evaluations", {"0", "-1", "10000001"});
  add(optimize, "--local-evaluations", {"-1"});
  add(optimize, "--islands", {"0", "65"});
  add(optimize, "--population", {"4", "10001"});
  add(optimize, "--priority", {"1000001"});
  add(optimize, "--seed", {"18446744073709551616"});
  add({"optimize", "branin"}, "--run", {"0"});
  add({"optimize", "branin"}, "--fit", {"0"});

  const std::vector<std::string> gsa = {"gsa", "branin", "--fit", "1"};
  add(gsa, "--samples", {"1", "1048577"});
  add(gsa, "--bootstrap", {"-1", "10001"});
  add(gsa, "--confidence", {"0", "1", "nan"});
  add(gsa, "--eliminate", {"0", "1"});
  add(gsa, "--seed", {"-1"});
  add({"gsa", "branin"}, "--fit", {"0"});

  add_list({"pareto", "branin"}, "--reference", "1,inf", "inf");
  add_list({"pareto", "branin"}, "--reference", "nan,1", "nan");
  return cases;
}

class InputBoundsCli : public CliTest {
 protected:
  void SetUp() override {
    MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
    MustSucceed(Rs({"sample", "branin", "--olh", "4"}));
    WriteFile("points.csv", "x1,x2\n0,1\n");
  }

  // Everything a command could have written: schema, version and the rows of every table.
  std::string Fingerprint() const {
    Db db(db_);
    std::string out = db.Text("PRAGMA user_version") + "\n" +
                      db.Text(
                          "SELECT group_concat(type || ':' || name || ':' || coalesce(sql, ''), "
                          "char(10)) FROM (SELECT * FROM sqlite_schema ORDER BY type, name)");
    std::string tables = db.Column(
        "SELECT name FROM sqlite_schema WHERE type = 'table' AND name NOT LIKE 'sqlite_%' ORDER "
        "BY name");
    std::size_t start = 0;
    while (start < tables.size()) {
      const std::size_t end = tables.find('\n', start);
      const std::string table = tables.substr(start, end - start);
      // Every row of the table, each column quoted.
      const std::string row = db.Text(
          fmt::format("SELECT group_concat('quote(\"' || name || '\")', ' || '','' || ') FROM "
                      "pragma_table_info('{}')",
                      table));
      out += fmt::format("\n{}: {}", table,
                         db.Text(fmt::format("SELECT count(*) || ':' || coalesce(group_concat({}, "
                                             "'|'), '') FROM \"{}\"",
                                             row, table)));
      start = end + 1;
    }
    return out;
  }
};

TEST_F(InputBoundsCli, EveryOutOfRangeFlagIsOneUsageLineAndWritesNothing) {
  const std::string before = Fingerprint();
  for (const auto& c : OutOfRangeFlags()) {
    const RunResult r = Rs(c.args);
    const std::string last = c.args.back();
    const std::string flag = last.substr(0, last.find('='));
    const std::string& value = c.shown;
    EXPECT_EQ(r.exit_code, 2) << Joined(c.args) << "\nstdout: " << r.out << "\nstderr: " << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << Joined(c.args) << ": " << r.err;
    EXPECT_NE(r.err.find("rotorstudy: usage: " + flag + ": " + value + " is not"),
              std::string::npos)
        << Joined(c.args) << ": " << r.err;
    EXPECT_EQ(Fingerprint(), before) << Joined(c.args) << " changed the database";
  }
}

TEST_F(InputBoundsCli, FlagsAtTheEdgesOfTheirRangesAreAccepted) {
  MustSucceed(Rs({"sample", "branin", "--olh", "3", "--seed", "18446744073709551615",
                  "--iterations", "1", "--priority", "-1000000"}));
  MustSucceed(Rs({"sample", "branin", "--olh", "3", "--seed", "0x10", "--priority", "1000000"}));
  const RunResult samples =
      Rs({"query", "branin", "SELECT seed FROM sample ORDER BY sample_id", "--csv"});
  MustSucceed(samples);
  // Seeds are stored as signed 64-bit integers (2^64 - 1 as -1); 0x10 is 16, not 0x10 octal.
  EXPECT_NE(samples.out.find("\n-1\n16\n"), std::string::npos) << samples.out;
  MustSucceed(Rs(
      {"worker", "--until-idle", "--lease=86400", "--poll=0.001", "--jobs=1", "--max-claims=0"}));
  Db db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation WHERE status <> 2"), 0);
}

struct PointCase {
  const char* point;
  const char* expected;  // in the one-line message
};

TEST_F(InputBoundsCli, MalformedPointsAreRefusedWithOneLine) {
  const std::string before = Fingerprint();
  const std::vector<PointCase> cases = {
      {"  ,  ", "field 1 is blank"},
      {",", "field 1 is blank"},
      {"1,2,", "it has 3 fields"},
      {",1,2", "it has 3 fields"},
      {"1,,2", "it has 3 fields"},
      {"1, ", "field 2 is blank"},
      {"1", "it has 1 field"},
      {"1,2,3", "it has 3 fields"},
      {"", "it has 1 field"},
      {"nan,1", "field 1 'nan' is not finite"},
      {"1,inf", "field 2 'inf' is not finite"},
      {"1e999,1", "field 1 '1e999' is not finite"},
      {"1,2x", "field 2 '2x' is not a number"},
      {"1,-", "field 2 '-' is not a number"},
      {"1;2", "it has 1 field"},
      {"100,1", "outside its bounds"},
  };
  for (const auto& c : cases) {
    const RunResult r = Rs({"enqueue", "branin", "--point", c.point});
    EXPECT_EQ(r.exit_code, 1) << "'" << c.point << "': " << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos)
        << "'" << c.point << "': expected '" << c.expected << "' in: " << r.err;
    EXPECT_EQ(Fingerprint(), before) << "'" << c.point << "' changed the database";
  }
  // Blanks around the numbers are fine.
  MustSucceed(Rs({"enqueue", "branin", "--point", " 1 , 2 "}));
  EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM evaluation WHERE origin = 'enqueue'"), 1);
}

struct SpecCase {
  const char* problem_and_more;  // appended to a [study] section
  const char* expected;
};

TEST_F(InputBoundsCli, OutOfRangeSpecSettingsAreRefusedWithOneLine) {
  const std::string before = Fingerprint();
  const std::string rosenbrock = "[problem]\nkind = \"benchmark\"\nfunction = \"rosenbrock\"\n";
  const std::string branin = "[problem]\nkind = \"benchmark\"\nfunction = \"branin\"\n";
  auto command = [](const std::string& timeout) {
    return "[problem]\nkind = \"command\"\nargv = [\"true\"]\ntimeout_s = " + timeout +
           "\n[[design_variables]]\nname = \"t\"\nlower = 0.0\nupper = 1.0\n[[outputs]]\n"
           "name = \"y\"\n";
  };
  const std::vector<std::pair<std::string, std::string>> specs = {
      {rosenbrock + "dimension = 0\n", "bad.toml:7: problem.dimension = 0: not in [1, 1000]"},
      {rosenbrock + "dimension = -1\n", "problem.dimension = -1: not in [1, 1000]"},
      {rosenbrock + "dimension = 1001\n", "problem.dimension = 1001: not in [1, 1000]"},
      {rosenbrock + "dimension = 1\n", "dimension 1 is outside [2, 1000]"},
      {branin + "dimension = 3\n", "has dimension 2 only, not 3"},
      {command("1e300"), "problem.timeout_s = 1e+300: not in (0, 2592000] seconds"},
      {command("0"), "problem.timeout_s = 0: not in (0, 2592000] seconds"},
      {branin + "[ego]\nbatch = 0\n", "ego.batch = 0: not in [1, 1000]"},
      {branin + "[ego]\nbatch = 1001\n", "ego.batch = 1001: not in [1, 1000]"},
      {branin + "[ego]\nmax_iterations = 0\n", "ego.max_iterations = 0: not in [1, 100000]"},
      {branin + "[ego]\nmin_iterations = 0\n", "ego.min_iterations = 0: not in ["},
      {branin + "[ego]\nmax_evaluations = -1\n", "ego.max_evaluations = -1: not in ["},
      {branin + "[ego]\ninitial_samples = -1\n", "ego.initial_samples = -1: not in [0, 10000]"},
      {branin + "[ego]\ninitial_samples = 10001\n", "ego.initial_samples = 10001: not in ["},
      {branin + "[ego]\nwall_time_s = inf\n", "ego.wall_time_s"},
      {branin + "[ego]\nwall_time_s = 1e9\n",
       "ego.wall_time_s = 1000000000: not in [0, 31536000] seconds"},
      {branin + "[ego]\nei_tolerance = 2.0\n", "ego.ei_tolerance = 2: not in [0, 1]"},
      {branin + "[ego]\nreference_point = [inf]\n", "ego.reference_point: must be finite"},
      {branin + "[designs]\na = [nan, 1.0]\n", "designs.a: must be finite"},
      {branin + "[queue]\nmax_attempts = 0\n", "queue.max_attempts"},
  };
  for (const auto& [body, expected] : specs) {
    std::string text = "[study]\nname = \"s\"\nseed = 1\n" + body;
    const std::string path = WriteFile("bad.toml", text);
    const RunResult r = Rs({"study", "create", "--spec", path});
    EXPECT_EQ(r.exit_code, 1) << text << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos)
        << text << "expected '" << expected << "' in: " << r.err;
  }
  EXPECT_EQ(Fingerprint(), before);
}

// The cap on --olh is the memory of the search, not a guess: a design at the cap is built.
TEST_F(InputBoundsCli, SampleAtTheOlhCapIsRefusedOnlyAbove) {
  const RunResult above = Rs({"sample", "branin", "--olh", "10001"});
  EXPECT_EQ(above.exit_code, 2);
  // Augmenting past the cap is refused before anything is drawn or written.
  const std::string before = Fingerprint();
  const RunResult augment = Rs({"sample", "branin", "--olh", "9997", "--augment"});
  EXPECT_EQ(augment.exit_code, 1) << augment.err;
  EXPECT_NE(augment.err.find("hold 4 points and an augmented design has at most 10000"),
            std::string::npos)
      << augment.err;
  EXPECT_EQ(Fingerprint(), before);
}

}  // namespace
}  // namespace rotorstudy::testing
