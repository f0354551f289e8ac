// The EGO driver through the binary (issue 7): a run records every iteration and proposal,
// stops by its rules, never re-proposes failed designs, handles two objectives, and `pareto`
// records the front with its hypervolume.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/cli_ego/ego_fixture.h"

namespace rotorstudy::testing {

TEST_F(EgoCli, RunRecordsIterationsProposalsAndStops) {
  MustSucceed(Rs({"study", "create", "--spec", BraninSpec()}));
  const RunResult run = Rs({"ego", "run", "branin-ego", "--quiet"});
  MustSucceed(run);
  EXPECT_NE(run.out.find("best feasible f = "), std::string::npos) << run.out;
  Db db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM sample"), 1);  // the initial OLH (10 points)
  EXPECT_EQ(db.Int("SELECT size FROM sample"), 10);
  const long long iterations = db.Int("SELECT count(*) FROM ego_iteration");
  EXPECT_GE(iterations, 2);  // min_iterations = 2
  EXPECT_LE(iterations, 4);  // max_iterations = 4
  EXPECT_EQ(db.Int("SELECT count(*) FROM ego_iteration WHERE state <> 'evaluated'"), 0);
  EXPECT_EQ(db.Int("SELECT count(*) FROM ego_proposal WHERE evaluation_id IS NULL"), 0);
  EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation WHERE origin = 'ego'"),
            db.Int("SELECT count(*) FROM ego_proposal"));
  EXPECT_EQ(db.Text("SELECT state FROM ego_run"), "stopped");
  EXPECT_NE(db.Text("SELECT stop_reason FROM ego_run"), "");
  // The first iteration's weight is the schedule's first, and the best value never gets worse.
  EXPECT_EQ(db.Real("SELECT weight FROM ego_iteration WHERE iteration = 0"), 0.2);
  EXPECT_EQ(db.Int("SELECT count(*) FROM ego_iteration WHERE best_after > best_before"), 0);
  EXPECT_LT(db.Real("SELECT min(best_value) FROM v_ego_progress"),
            db.Real("SELECT min(f) FROM v_evaluations_branin_ego WHERE origin = 'sample'"));
  const RunResult status = Rs({"ego", "status", "branin-ego", "--json"});
  MustSucceed(status);
  const nlohmann::json parsed = nlohmann::json::parse(status.out);
  EXPECT_TRUE(parsed["iterations"][0].contains("max_expected_improvement")) << status.out;
  EXPECT_EQ(parsed["runs"][0]["state"], "stopped") << status.out;
}

TEST_F(EgoCli, BatchMembersAreDistinctFromEachOtherAndFromTheData) {
  MustSucceed(Rs({"study", "create", "--spec", BraninSpec("min_distance = 0.05\n")}));
  MustSucceed(Rs({"ego", "run", "branin-ego", "--quiet", "--max-iterations", "2", "--batch", "6"}));
  Db db(db_);
  // Unit-cube distances between every pair of distinct designs of the study.
  const double closest = db.Real(
      "WITH u AS (SELECT evaluation_id AS id, (x1 + 5) / 15.0 AS a, x2 / 15.0 AS b FROM "
      "v_evaluations_branin_ego) SELECT min(sqrt((p.a - q.a) * (p.a - q.a) + (p.b - q.b) * (p.b - "
      "q.b))) FROM u p JOIN u q ON p.id < q.id JOIN evaluation e ON e.evaluation_id = q.id WHERE "
      "e.origin = 'ego'");
  EXPECT_GE(closest, 0.05 - 1e-9);
}

TEST_F(EgoCli, FailedEvaluationsAreKeptExcludedAndNeverReproposed) {
  // A model that fails on a quarter of the square and is a shifted sphere elsewhere.
  const std::string spec = WriteFile(
      "failing.toml",
      "[study]\nname = \"failing\"\nseed = 2\n[problem]\nkind = \"command\"\nargv = [\"sh\", "
      "\"-c\", \"read line; a=$(echo \\\"$line\\\" | sed 's/.*\\\"a\\\": "
      "*\\\\([-0-9.e+]*\\\\).*/\\\\1/'); "
      "b=$(echo \\\"$line\\\" | sed 's/.*\\\"b\\\": *\\\\([-0-9.e+]*\\\\).*/\\\\1/'); awk -v a=$a "
      "-v "
      "b=$b 'BEGIN { if (a > 0.6 && b > 0.6) print \\\"{\\\\\\\"failed\\\\\\\": \\\\\\\"no "
      "trim\\\\\\\"}\\\"; "
      "else printf \\\"{\\\\\\\"y\\\\\\\": %.17g}\\\\n\\\", (a-0.3)^2 + (b-0.4)^2 }'\"]\n"
      "[[design_variables]]\nname = \"a\"\nlower = 0.0\nupper = 1.0\n[[design_variables]]\nname "
      "= \"b\"\nlower = 0.0\nupper = 1.0\n[[outputs]]\nname = \"y\"\n[ego]\ninitial_samples = "
      "12\nbatch = 4\nmax_iterations = 3\nmin_distance = 0.02\n");
  MustSucceed(Rs({"study", "create", "--spec", spec}));
  MustSucceed(Rs({"ego", "run", "failing", "--quiet"}));
  Db db(db_);
  EXPECT_GT(db.Int("SELECT count(*) FROM evaluation WHERE status = 3"), 0)
      << "the OLH hits the failing corner";
  EXPECT_EQ(db.Int("SELECT count(*) FROM ego_iteration WHERE state <> 'evaluated'"), 0);
  EXPECT_GE(db.Int("SELECT count(*) FROM ego_iteration"), 2);
  // No proposal lands within the distinctness radius of a failed design.
  EXPECT_EQ(db.Int("SELECT count(*) FROM v_evaluations_failing p JOIN v_evaluations_failing f ON "
                   "f.status = 'failed' AND f.evaluation_id < p.evaluation_id JOIN evaluation e ON "
                   "e.evaluation_id = p.evaluation_id AND e.origin = 'ego' WHERE (p.a - f.a) * "
                   "(p.a - f.a) + (p.b - f.b) * (p.b - f.b) < 0.02 * 0.02"),
            0);
  // The fits of the recorded proposals excluded every failed row.
  EXPECT_NE(
      db.Text("SELECT models FROM ego_iteration WHERE iteration = 0").find("\"excluded_rows\":["),
      std::string::npos);
  EXPECT_EQ(
      db.Text("SELECT models FROM ego_iteration WHERE iteration = 0").find("\"excluded_rows\":[]"),
      std::string::npos);
}

TEST_F(EgoCli, TwoObjectivesRunTheModifiedEgoAndParetoRecordsTheFront) {
  const std::string spec = WriteFile(
      "zdt.toml",
      "[study]\nname = \"zdt1-ego\"\nseed = 9\n[problem]\nkind = \"benchmark\"\nfunction = "
      "\"zdt1\"\ndimension = 3\n[ego]\ninitial_samples = 12\nbatch = 4\nmax_iterations = 2\n"
      "reference_point = [1.1, 10.0]\nmulti_objective = \"pareto\"\n");
  MustSucceed(Rs({"study", "create", "--spec", spec}));
  MustSucceed(Rs({"ego", "run", "zdt1-ego", "--quiet"}));
  Db db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM ego_iteration"), 2);
  EXPECT_GT(db.Real("SELECT best_after FROM ego_iteration WHERE iteration = 1"),
            0.0);  // hypervolume
  const RunResult pareto = Rs(
      {"pareto", "zdt1-ego", "--reference", "1.1,10", "--plot", dir_.File("front.svg"), "--json"});
  MustSucceed(pareto);
  EXPECT_NE(pareto.out.find("\"hypervolume\""), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir_.File("front.svg")));
  // Members are non-dominated among all evaluations.
  EXPECT_EQ(db.Int("SELECT count(*) FROM v_pareto m JOIN v_evaluations_zdt1_ego a ON "
                   "a.evaluation_id = m.evaluation_id JOIN v_evaluations_zdt1_ego b ON b.status = "
                   "'done' AND b.f1 <= a.f1 AND b.f2 <= a.f2 AND (b.f1 < a.f1 OR b.f2 < a.f2)"),
            0);
  EXPECT_GE(db.Int("SELECT count(*) FROM v_pareto"), 2);
  // The recorded hypervolume matches the members' 2-D area with respect to the reference.
  EXPECT_NEAR(db.Real("SELECT hypervolume FROM pareto_set"),
              db.Real("WITH m AS (SELECT a.f1, a.f2, row_number() OVER (ORDER BY a.f1) AS k FROM "
                      "v_pareto p JOIN v_evaluations_zdt1_ego a USING (evaluation_id)) SELECT "
                      "sum((coalesce((SELECT n.f1 FROM m n WHERE n.k = m.k + 1), 1.1) - m.f1) * "
                      "(10.0 - m.f2)) FROM m"),
              1e-9);
}

TEST_F(EgoCli, TwoObjectivesWithoutTheKeyRunEhviAndFreezeIt) {
  const std::string spec = WriteFile(
      "zdt.toml",
      "[study]\nname = \"zdt1-ego\"\nseed = 9\n[problem]\nkind = \"benchmark\"\nfunction = "
      "\"zdt1\"\ndimension = 3\n[ego]\ninitial_samples = 12\nbatch = 4\nmax_iterations = 2\n"
      "min_iterations = 2\nreference_point = [1.1, 10.0]\n");
  MustSucceed(Rs({"study", "create", "--spec", spec}));
  MustSucceed(Rs({"ego", "run", "zdt1-ego", "--quiet"}));
  Db db(db_);
  EXPECT_EQ(db.Text("SELECT json_extract(settings, '$.multi_objective') FROM ego_run"), "ehvi");
  EXPECT_EQ(db.Int("SELECT count(*) FROM ego_iteration"), 2);
  // Batches of 4: the first member a maximum of the EHVI, the others kriging-believer maxima.
  EXPECT_EQ(db.Int("SELECT count(*) FROM ego_proposal"), 8);
  EXPECT_EQ(db.Int("SELECT count(*) FROM ego_proposal WHERE position = 0 AND source IN "
                   "('local-maximum', 'pool')"),
            2);
  EXPECT_EQ(db.Int("SELECT count(*) FROM ego_proposal WHERE position > 0 AND source = 'believer'"),
            6);
  EXPECT_EQ(db.Int("SELECT count(*) FROM ego_proposal WHERE NOT (criterion > 0)"), 0);
  EXPECT_GT(db.Real("SELECT best_after FROM ego_iteration WHERE iteration = 1"), 0.0);
}

TEST_F(EgoCli, TwoObjectivesRunParegoWhenAsked) {
  const std::string spec = WriteFile(
      "zdt.toml",
      "[study]\nname = \"zdt1-ego\"\nseed = 9\n[problem]\nkind = \"benchmark\"\nfunction = "
      "\"zdt1\"\ndimension = 3\n[ego]\ninitial_samples = 12\nbatch = 3\nmax_iterations = 2\n"
      "min_iterations = 2\nmulti_objective = \"parego\"\n");
  MustSucceed(Rs({"study", "create", "--spec", spec}));
  MustSucceed(Rs({"ego", "run", "zdt1-ego", "--quiet"}));
  Db db(db_);
  EXPECT_EQ(db.Text("SELECT json_extract(settings, '$.multi_objective') FROM ego_run"), "parego");
  EXPECT_EQ(db.Int("SELECT count(*) FROM ego_proposal"), 6);
  EXPECT_GT(db.Real("SELECT best_after FROM ego_iteration WHERE iteration = 1"), 0.0);
}

TEST_F(EgoCli, RunAndResumeRefuseWhatTheyCannotDo) {
  MustSucceed(Rs({"study", "create", "--spec", BraninSpec()}));
  const RunResult resume = Rs({"ego", "resume", "branin-ego"});
  EXPECT_EQ(resume.exit_code, 1);
  EXPECT_NE(resume.err.find("no running EGO run"), std::string::npos) << resume.err;
  const RunResult status = Rs({"ego", "status", "branin-ego"});
  EXPECT_EQ(status.exit_code, 1);
  MustSucceed(Rs({"ego", "run", "branin-ego", "--quiet", "--max-iterations", "1"}));
  // A second run starts from everything evaluated so far, with its own seed.
  MustSucceed(Rs({"ego", "run", "branin-ego", "--quiet", "--max-iterations", "1"}));
  Db db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM ego_run"), 2);
  EXPECT_EQ(db.Int("SELECT count(*) FROM sample"), 1);
  EXPECT_GT(db.Int("SELECT initial_cutoff FROM ego_run WHERE ordinal = 1"),
            db.Int("SELECT initial_cutoff FROM ego_run WHERE ordinal = 0"));
  const RunResult bad = Rs({"ego", "run", "branin-ego", "--variant", "magic"});
  EXPECT_EQ(bad.exit_code, 2);
}

TEST_F(EgoCli, ThreeObjectiveDtlz2RunsThroughTheStoreByEhvi) {
  // Issue 19 item 2: `objectives = 3` in the spec makes f1, f2, f3 of DTLZ2 the objectives.
  const std::string spec = WriteFile(
      "dtlz2.toml",
      "[study]\nname = \"dtlz2-ego\"\nseed = 19\n[problem]\nkind = \"benchmark\"\nfunction = "
      "\"dtlz2\"\ndimension = 6\nobjectives = 3\n[ego]\ninitial_samples = 12\nbatch = 3\n"
      "max_iterations = 2\nreference_point = [1.1, 1.1, 1.1]\n");
  MustSucceed(Rs({"study", "create", "--spec", spec}));
  MustSucceed(Rs({"ego", "run", "dtlz2-ego", "--quiet"}));
  Db db(db_);
  EXPECT_EQ(db.Text("SELECT json_extract(settings, '$.multi_objective') FROM ego_run"), "ehvi");
  EXPECT_EQ(db.Int("SELECT json_array_length(settings, '$.objectives') FROM ego_run"), 3);
  EXPECT_EQ(db.Int("SELECT count(*) FROM ego_iteration WHERE state = 'evaluated'"), 2);
  EXPECT_EQ(db.Int("SELECT count(*) FROM v_evaluations_dtlz2_ego WHERE f3 IS NOT NULL"), 18);
}

}  // namespace rotorstudy::testing
