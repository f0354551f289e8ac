// A whole benchmark workflow through the binary: create, sample, work, query, export, status;
// reproducibility bit for bit; idempotent enqueue and cache reuse; read-only queries.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/cli/cli_fixture.h"

namespace rotorstudy::testing {

class WorkflowCli : public CliTest {
 protected:
  void SampleAndWork(const std::string& spec, const std::string& study, int n) {
    MustSucceed(Rs({"study", "create", "--spec", Example(spec)}));
    MustSucceed(Rs({"sample", study, "--olh", std::to_string(n)}));
    MustSucceed(Rs({"worker", "--until-idle", "--jobs", "2", "--quiet"}));
  }
  std::string ReadFile(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
};

TEST_F(WorkflowCli, SampleWorkAndQueryABenchmark) {
  SampleAndWork("hartmann6.toml", "hartmann6", 40);
  Db db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM v_evaluations_hartmann6 WHERE status = 'done'"), 40);
  EXPECT_EQ(db.Int("SELECT count(*) FROM result"), 40);
  EXPECT_EQ(db.Int("SELECT count(*) FROM sample_point"), 40);
  // Latin property of the stored sample: each variable has 40 distinct strata.
  for (int j = 1; j <= 6; ++j) {
    EXPECT_EQ(db.Int("SELECT count(DISTINCT CAST(x" + std::to_string(j) +
                     " * 40 AS INTEGER)) FROM v_evaluations_hartmann6"),
              40);
  }
  const RunResult best = Rs({"query", "hartmann6", "SELECT value FROM v_best", "--csv"});
  MustSucceed(best);
  EXPECT_EQ(best.out.substr(0, 6), "value\n");
  EXPECT_LT(std::stod(best.out.substr(6)), -0.1);
  const RunResult status = Rs({"status", "hartmann6", "--json"});
  MustSucceed(status);
  EXPECT_EQ(nlohmann::json::parse(status.out)["done"], 40) << status.out;
}

TEST_F(WorkflowCli, SameSeedGivesTheSamePointsAndResultsBitForBit) {
  SampleAndWork("branin.toml", "branin", 30);
  const std::string first_db = db_;
  db_ = dir_.File("second.db");
  SampleAndWork("branin.toml", "branin", 30);
  const std::string sql =
      "SELECT printf('%!.17g %!.17g %!.17g', x1, x2, f) FROM v_evaluations_branin ORDER BY "
      "evaluation_id";
  const std::string a = Db(first_db).Column(sql);
  const std::string b = Db(db_).Column(sql);
  EXPECT_EQ(a, b);
  EXPECT_EQ(Db(first_db).Int("SELECT count(*) FROM v_evaluations_branin"), 30);
  // Another seed gives another sample.
  MustSucceed(Rs({"sample", "branin", "--olh", "30", "--seed", "99"}));
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  EXPECT_NE(Db(db_).Column("SELECT printf('%!.17g', x1) FROM v_evaluations_branin WHERE "
                           "sample_id = 2 ORDER BY evaluation_id"),
            Db(db_).Column("SELECT printf('%!.17g', x1) FROM v_evaluations_branin WHERE "
                           "sample_id = 1 ORDER BY evaluation_id"));
}

TEST_F(WorkflowCli, AugmentedSampleKeepsEarlierPointsAndFillsNewStrata) {
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  MustSucceed(Rs({"sample", "branin", "--olh", "10"}));
  const std::string before = Db(db_).Column("SELECT x1 FROM v_evaluations_branin ORDER BY 1");
  MustSucceed(Rs({"sample", "branin", "--olh", "10", "--augment"}));
  Db db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation"), 20);
  EXPECT_EQ(db.Column("SELECT x1 FROM v_evaluations_branin WHERE sample_id = 1 ORDER BY 1"),
            before);
  // The union is Latin on the 20-grid of x1 in [-5, 10].
  EXPECT_EQ(db.Int("SELECT count(DISTINCT CAST((x1 + 5) / 15 * 20 AS INTEGER)) FROM "
                   "v_evaluations_branin"),
            20);
  EXPECT_EQ(db.Text("SELECT generator FROM sample WHERE ordinal = 1"), "olh-ese-augment");
}

TEST_F(WorkflowCli, EnqueueIsIdempotentAndRejectsBadPointsWithoutWriting) {
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  MustSucceed(Rs({"enqueue", "branin", "--point", "1,2", "--design", "optimum"}));
  MustSucceed(Rs({"enqueue", "branin", "--point", "1.0,2.0"}));
  EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM evaluation"), 2);
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"enqueue", "branin", "--point", "1,2", "--point", "11,2"},
        std::vector<std::string>{"enqueue", "branin", "--point", "1"},
        std::vector<std::string>{"enqueue", "branin", "--point", "1,abc"},
        std::vector<std::string>{"enqueue", "branin", "--design", "nonexistent"},
        std::vector<std::string>{"enqueue", "branin", "--point", "nan,1"}}) {
    const RunResult r = Rs(bad);
    EXPECT_EQ(r.exit_code, 1) << bad.back();
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
  }
  EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM evaluation"), 2);
  EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM design_point"), 2);
}

TEST_F(WorkflowCli, EnqueueFromCsvByVariableName) {
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  const std::string csv =
      WriteFile("points.csv", "x2,x1\n12.275,-3.141592653589793\n2.275,3.14159\n");
  MustSucceed(Rs({"enqueue", "branin", "--csv", csv}));
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  Db db(db_);
  EXPECT_NEAR(db.Real("SELECT min(f) FROM v_evaluations_branin"), 0.397887, 1e-5);
  const std::string bad = WriteFile("bad.csv", "x1,x2\n1,2\n1,oops\n");
  const RunResult r = Rs({"enqueue", "branin", "--csv", bad});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.csv:3"), std::string::npos) << r.err;
  EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation"), 2);
}

TEST_F(WorkflowCli, IdenticalStudiesReuseEachOthersResults) {
  SampleAndWork("branin.toml", "branin", 12);
  const std::string copy = WriteFile(
      "copy.toml",
      "[study]\nname = \"branin-copy\"\nseed = 20261211\n[problem]\nkind = \"benchmark\"\n"
      "function = \"branin\"\n");
  MustSucceed(Rs({"study", "create", "--spec", copy}));
  const RunResult sample = Rs({"sample", "branin-copy", "--olh", "12", "--json"});
  MustSucceed(sample);
  // Same study seed and ordinal: the same points, all answered by the cache.
  EXPECT_EQ(nlohmann::json::parse(sample.out)["reused"], 12) << sample.out;
  Db db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM result"), 12);
  EXPECT_EQ(db.Int("SELECT count(*) FROM v_evaluations_branin_copy WHERE status = 'done' AND "
                   "cached = 1"),
            12);
}

TEST_F(WorkflowCli, QueryIsReadOnly) {
  SampleAndWork("branin.toml", "branin", 5);
  for (const char* sql : {"DELETE FROM evaluation", "UPDATE result SET f = 0",
                          "DROP VIEW v_best_branin", "INSERT INTO study (name) VALUES ('x')",
                          "PRAGMA journal_mode = DELETE", "ATTACH DATABASE 'x.db' AS x"}) {
    const RunResult r = Rs({"query", "branin", sql});
    EXPECT_EQ(r.exit_code, 1) << sql;
    EXPECT_NE(r.err.find("read-only"), std::string::npos) << sql << ": " << r.err;
  }
  Db db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation"), 5);
  EXPECT_EQ(db.IntegrityCheck(), "ok");
  const RunResult json =
      Rs({"query", "branin", "SELECT evaluation_id, f FROM v_evaluations", "--json"});
  MustSucceed(json);
  EXPECT_NE(json.out.find("\"evaluation_id\": 1"), std::string::npos) << json.out;
}

TEST_F(WorkflowCli, ExportWritesEveryRowAsCsvAndJson) {
  SampleAndWork("zdt1.toml", "zdt1", 15);
  MustSucceed(Rs({"export", "zdt1", "--csv", dir_.File("out.csv")}));
  MustSucceed(Rs({"export", "zdt1", "--json", dir_.File("out.json")}));
  const std::string csv = ReadFile(dir_.File("out.csv"));
  EXPECT_EQ(LineCount(csv), 16);
  EXPECT_EQ(csv.substr(0, csv.find('\n')).find("evaluation_id,status"), 0u);
  EXPECT_NE(csv.find(",f1,f2"), std::string::npos);
  const std::string json = ReadFile(dir_.File("out.json"));
  EXPECT_EQ(json.front(), '[');
  int objects = 0;
  for (std::size_t p = json.find("\"evaluation_id\""); p != std::string::npos;
       p = json.find("\"evaluation_id\"", p + 1)) {
    ++objects;
  }
  EXPECT_EQ(objects, 15);
}

TEST_F(WorkflowCli, CancelAndRetry) {
  MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
  MustSucceed(Rs({"sample", "branin", "--olh", "6"}));
  MustSucceed(Rs({"cancel", "branin"}));
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM evaluation WHERE status = 4"), 6);
  MustSucceed(Rs({"retry", "branin"}));
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM evaluation WHERE status = 2"), 6);
}

TEST_F(WorkflowCli, EvalRunsOneDesignWithoutADatabase) {
  const RunResult r =
      RunBinary({"eval", "--spec", Example("branin.toml"), "--design", "optimum", "--json"});
  MustSucceed(r);
  EXPECT_NEAR(nlohmann::json::parse(r.out)["outputs"]["f"].get<double>(), 0.397887357729738, 1e-12)
      << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir_.File("rotorstudy.db")));
}

}  // namespace rotorstudy::testing
