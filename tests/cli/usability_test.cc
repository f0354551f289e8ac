// Issue 13, item 5: what a user runs into. `eval NAME --evaluation ID` re-evaluates a stored
// design beside its stored values and says whether it is feasible; Ctrl-C stops `ego run` and
// `worker` with the command that goes on and a non-zero exit; `ego status` tells an interrupted
// run from a running one; `ego run` reports each finished evaluation. Item 4: one meaning per
// flag, reports on stdout, null for a non-finite number in JSON, fractions unless named percent.
#include <fmt/format.h>
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "tests/cli/cli_fixture.h"

namespace rotorstudy::testing {
namespace {

// ZDT1 in 3-D with f1 (= x1 >= 0) as a margin: feasible exactly where x1 = 0.
constexpr const char* kConstrainedSpec =
    "[study]\nname = \"zc\"\nseed = 7\n[problem]\nkind = \"benchmark\"\nfunction = \"zdt1\"\n"
    "dimension = 3\nobjectives = [\"f2\"]\nconstraints = [\"f1\"]\n[designs]\nedge = [0.0, 0.5, "
    "0.5]\ninside = [0.5, 0.5, 0.5]\n";

// A command evaluator that takes 0.4 s per design, with a short EGO run.
constexpr const char* kSlowEgoSpec =
    "[study]\nname = \"slow\"\nseed = 5\n[problem]\nkind = \"command\"\nargv = [\"sh\", \"-c\", "
    "\"read line; sleep 0.4; echo '{\\\"y\\\": 1.5}'\"]\n[[design_variables]]\nname = \"t\"\n"
    "lower = 0.0\nupper = 1.0\n[[outputs]]\nname = \"y\"\n[ego]\ninitial_samples = 6\nbatch = "
    "2\nmax_iterations = 3\n";

class UsabilityCli : public CliTest {
 protected:
  // Waits (up to 60 s) until `path` contains `text`.
  bool WaitForText(const std::string& path, const std::string& text) {
    for (int i = 0; i < 600; ++i) {
      if (Slurp(path).find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }
};

TEST_F(UsabilityCli, EvalReEvaluatesAStoredEvaluationBesideItsStoredValues) {
  MustSucceed(Rs({"study", "create", "--spec", WriteFile("zc.toml", kConstrainedSpec)}));
  MustSucceed(Rs({"enqueue", "zc", "--design", "inside"}));
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  const RunResult table = Rs({"eval", "zc", "--evaluation", "1"});
  MustSucceed(table);
  EXPECT_NE(table.out.find("evaluation 1 of study 'zc' (done, stored at fidelity default)"),
            std::string::npos)
      << table.out;
  EXPECT_NE(table.out.find("stored"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("change_percent"), std::string::npos) << table.out;
  const RunResult json = Rs({"eval", "zc", "--evaluation", "1", "--json"});
  MustSucceed(json);
  const nlohmann::json parsed = nlohmann::json::parse(json.out);
  EXPECT_EQ(parsed["design"], nlohmann::json({{"x1", 0.5}, {"x2", 0.5}, {"x3", 0.5}})) << json.out;
  EXPECT_EQ(parsed["evaluation_id"], 1);
  EXPECT_EQ(parsed["same_evaluator"], true);
  // The recomputed and the stored outputs are the same numbers.
  EXPECT_EQ(parsed["outputs"], parsed["stored_outputs"]) << json.out;
  // The evaluation fixes design and condition; an unknown evaluation names the study.
  const RunResult both = Rs({"eval", "zc", "--evaluation", "1", "--design", "edge"});
  EXPECT_EQ(both.exit_code, 2) << both.err;
  EXPECT_NE(both.err.find("drop --spec, --design, --point and --condition"), std::string::npos)
      << both.err;
  const RunResult missing = Rs({"eval", "zc", "--evaluation", "99"});
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("study 'zc' has no evaluation 99"), std::string::npos) << missing.err;
  EXPECT_EQ(Rs({"eval", "zc"}).exit_code, 2);
}

TEST_F(UsabilityCli, EvalReportsFeasibility) {
  const std::string spec = WriteFile("zc.toml", kConstrainedSpec);
  const RunResult edge = RunBinary({"eval", "--spec", spec, "--design", "edge"});
  MustSucceed(edge);
  EXPECT_NE(edge.out.find("feasible: yes (f1 <= 0)"), std::string::npos) << edge.out;
  const RunResult inside = RunBinary({"eval", "--spec", spec, "--design", "inside"});
  MustSucceed(inside);
  EXPECT_NE(inside.out.find("feasible: no: f1 = 0.5 > 0"), std::string::npos) << inside.out;
  const RunResult json = RunBinary({"eval", "--spec", spec, "--design", "inside", "--json"});
  const nlohmann::json parsed = nlohmann::json::parse(json.out);
  EXPECT_EQ(parsed["feasible"], false) << json.out;
  EXPECT_EQ(parsed["violated"], nlohmann::json::array({"f1 = 0.5 > 0"})) << json.out;
}

TEST_F(UsabilityCli, CtrlCStopsEgoRunWithTheResumeCommandAndStatusSaysInterrupted) {
  MustSucceed(Rs({"study", "create", "--spec", WriteFile("slow.toml", kSlowEgoSpec)}));
  const std::string err = dir_.File("ego.err");
  const pid_t driver = Spawn({"ego", "run", "slow"}, err);
  // Progress per finished evaluation, then the interruption.
  ASSERT_TRUE(WaitForText(err, "initial sample: 1 of 6 evaluated")) << Slurp(err);
  kill(driver, SIGINT);
  EXPECT_EQ(Wait(driver), 128 + SIGINT) << Slurp(err);
  EXPECT_NE(Slurp(err).find("`rotorstudy ego resume slow` continues the run"), std::string::npos)
      << Slurp(err);
  Db db(db_);
  EXPECT_EQ(db.Text("SELECT state FROM ego_run"), "running");
  EXPECT_EQ(db.Int("SELECT count(*) FROM ego_driver"), 0);  // the lock was given up
  const RunResult status = Rs({"ego", "status", "slow"});
  MustSucceed(status);
  EXPECT_NE(status.out.find("run 0: interrupted: no driver holds the study; `rotorstudy ego "
                            "resume slow` continues it"),
            std::string::npos)
      << status.out;
  const nlohmann::json json = nlohmann::json::parse(Rs({"ego", "status", "slow", "--json"}).out);
  EXPECT_EQ(json["runs"][0]["state"], "interrupted");
  EXPECT_EQ(json["runs"][0]["resume_command"], "rotorstudy ego resume slow");
  // While a driver runs, status says so and names it.
  const pid_t resumed = Spawn({"ego", "resume", "slow"}, dir_.File("resume.err"));
  ASSERT_TRUE(WaitForText(dir_.File("resume.err"), "evaluated")) << Slurp(dir_.File("resume.err"));
  const RunResult running = Rs({"ego", "status", "slow"});
  EXPECT_NE(running.out.find("run 0: running (driver: pid " + std::to_string(resumed)),
            std::string::npos)
      << running.out;
  EXPECT_EQ(Wait(resumed), 0) << Slurp(dir_.File("resume.err"));
  EXPECT_EQ(db.Text("SELECT state FROM ego_run"), "stopped");
  EXPECT_NE(Slurp(dir_.File("resume.err")).find("designs proposed in "), std::string::npos);
}

TEST_F(UsabilityCli, CtrlCStopsTheWorkerWithANonZeroExitAndTheCommandThatGoesOn) {
  MustSucceed(Rs({"study", "create", "--spec", WriteFile("slow.toml", kSlowEgoSpec)}));
  MustSucceed(Rs({"sample", "slow", "--olh", "10", "--iterations", "2"}));
  // As a terminal's Ctrl-C would, through timeout(1), so that stdout can be read.
  const std::string out = dir_.File("worker.out");
  const int status = std::system(
      fmt::format("timeout --preserve-status -s INT 0.8 '{}' --db '{}' worker --study slow > '{}'",
                  Binary(), db_, out)
          .c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT) << Slurp(out);
  EXPECT_NE(Slurp(out).find("worker: stopped by SIGINT; each evaluation it claimed is recorded or "
                            "back in the queue: `rotorstudy worker slow` goes on"),
            std::string::npos)
      << Slurp(out);
  Db db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation WHERE status = 1"), 0);
  EXPECT_GE(db.Int("SELECT count(*) FROM evaluation WHERE status = 0"), 1);
}

// Issue 13, item 4: one meaning per flag.
TEST_F(UsabilityCli, FlagsMeanOneThingInEveryCommand) {
  const std::string zc = WriteFile("zc.toml", kConstrainedSpec);
  // --design names, --point gives values, in eval as in enqueue.
  MustSucceed(RunBinary({"eval", "--spec", zc, "--point", "0,0.5,0.5"}));
  const RunResult values = RunBinary({"eval", "--spec", zc, "--design", "0,0.5,0.5"});
  EXPECT_EQ(values.exit_code, 2);
  EXPECT_NE(values.err.find("--design takes a design's name; give values with --point 0,0.5,0.5"),
            std::string::npos)
      << values.err;
  const RunResult name = RunBinary({"eval", "--spec", zc, "--point", "edge"});
  EXPECT_EQ(name.exit_code, 2);
  EXPECT_NE(name.err.find("name a design with --design edge"), std::string::npos) << name.err;
  EXPECT_EQ(RunBinary({"eval", "--spec", zc, "--design", "edge", "--point", "0,0.5,0.5"}).exit_code,
            2);
  // --plot DIR where a command draws several pictures, FILE.svg where it draws one.
  const RunResult svg = RunBinary({"eval", "--spec", zc, "--design", "edge", "--plot", "a.svg"});
  EXPECT_EQ(svg.exit_code, 2);
  EXPECT_NE(svg.err.find("draws several pictures; give a directory"), std::string::npos) << svg.err;
  const std::string rotor = SourceDir() + "/examples/rotor/config2_structure.toml";
  const RunResult dir = RunBinary({"blade", "modes", "--spec", rotor, "--plot", dir_.File("fan")});
  EXPECT_EQ(dir.exit_code, 2);
  EXPECT_NE(dir.err.find("draws one picture; give a file name ending in .svg"), std::string::npos)
      << dir.err;
  const RunResult hhc = RunBinary({"hhc", "run", "--spec",
                                   SourceDir() + "/examples/rotor/baseline_plain_flap.toml",
                                   "--design", "baseline", "--control", "power", "--plot", "h.svg"});
  EXPECT_EQ(hhc.exit_code, 2);
  EXPECT_NE(hhc.err.find("draws several pictures; give a directory"), std::string::npos) << hhc.err;
  // The study is positional for the worker too (--study stays an alias), the worker's own limit
  // is --max-claims, and --json reports what it did.
  MustSucceed(Rs({"study", "create", "--spec", zc}));
  MustSucceed(Rs({"enqueue", "zc", "--design", "edge", "--design", "inside"}));
  const RunResult old = Rs({"worker", "zc", "--max-evaluations", "1"});
  EXPECT_EQ(old.exit_code, 2);
  EXPECT_NE(old.err.find("worker --max-evaluations is now --max-claims 1"), std::string::npos)
      << old.err;
  const RunResult one = Rs({"worker", "zc", "--max-claims", "1", "--json", "--quiet"});
  MustSucceed(one);
  const nlohmann::json summary = nlohmann::json::parse(one.out);
  EXPECT_EQ(summary["evaluations"], 1) << one.out;
  EXPECT_EQ(summary["stopped_by"], nullptr);
  const RunResult alias = Rs({"worker", "--study", "zc", "--until-idle", "--json", "--quiet"});
  MustSucceed(alias);
  EXPECT_EQ(nlohmann::json::parse(alias.out)["done"], 1) << alias.out;
  EXPECT_EQ(Rs({"worker", "zc", "--study", "other"}).exit_code, 2);
}

TEST_F(UsabilityCli, EgoRunReportsAsJson) {
  MustSucceed(
      Rs({"study", "create", "--spec", SourceDir() + "/examples/benchmarks/branin_ego.toml"}));
  const RunResult run =
      Rs({"ego", "run", "branin-ego", "--max-iterations", "2", "--json", "--quiet"});
  MustSucceed(run);
  const nlohmann::json s = nlohmann::json::parse(run.out);
  EXPECT_EQ(s["study"], "branin-ego");
  EXPECT_EQ(s["iterations"], 2);
  EXPECT_EQ(s["stop_reason"], "max_iterations");
  EXPECT_EQ(s["interrupted_by"], nullptr);
  // ego status draws one picture: a directory is refused, a .svg file is written.
  const RunResult as_dir = Rs({"ego", "status", "branin-ego", "--plot", dir_.File("conv")});
  EXPECT_EQ(as_dir.exit_code, 2);
  EXPECT_NE(as_dir.err.find("draws one picture; give a file name ending in .svg"),
            std::string::npos)
      << as_dir.err;
  MustSucceed(Rs({"ego", "status", "branin-ego", "--plot", dir_.File("conv.svg")}));
  EXPECT_TRUE(std::filesystem::exists(dir_.File("conv.svg")));
  Db db(db_);
  EXPECT_DOUBLE_EQ(s["best"]["value"].get<double>(),
                   db.Real("SELECT min(f) FROM v_evaluations_branin_ego"));
}

// Issue 13, item 5: `pareto` takes the reference `ego run` used, so both report one hypervolume.
TEST_F(UsabilityCli, ParetoUsesTheReferenceOfTheEgoRunByDefault) {
  for (const bool in_spec : {true, false}) {
    SCOPED_TRACE(in_spec ? "spec reference" : "the run's nadir reference");
    std::filesystem::remove(db_);
    const std::string spec = WriteFile(
        "zdt.toml",
        std::string("[study]\nname = \"zdt\"\nseed = 9\n[problem]\nkind = \"benchmark\"\n"
                    "function = \"zdt1\"\ndimension = 3\n[ego]\ninitial_samples = 12\nbatch = 3\n"
                    "max_iterations = 2\n") +
            (in_spec ? "reference_point = [1.1, 10.0]\n" : ""));
    MustSucceed(Rs({"study", "create", "--spec", spec}));
    const RunResult run = Rs({"ego", "run", "zdt", "--json", "--quiet"});
    MustSucceed(run);
    const double run_hv = nlohmann::json::parse(run.out)["hypervolume"].get<double>();
    const RunResult pareto = Rs({"pareto", "zdt", "--json"});
    MustSucceed(pareto);
    const nlohmann::json p = nlohmann::json::parse(pareto.out);
    EXPECT_EQ(p["reference_rule"], in_spec ? "spec" : "ego-run") << pareto.out;
    EXPECT_NEAR(p["hypervolume"].get<double>(), run_hv, 1e-12 * std::abs(run_hv)) << pareto.out;
    // An explicit reference still wins, and --plot wants an .svg file.
    const RunResult explicit_ref = Rs({"pareto", "zdt", "--reference", "2,20", "--json"});
    EXPECT_EQ(nlohmann::json::parse(explicit_ref.out)["reference_rule"], "explicit");
    EXPECT_EQ(Rs({"pareto", "zdt", "--plot", dir_.File("plots")}).exit_code, 2);
  }
}

TEST_F(UsabilityCli, StudyDeleteNeedsYesAndRenameKeepsEverything) {
  MustSucceed(Rs({"study", "create", "--spec", SourceDir() + "/examples/benchmarks/branin.toml"}));
  MustSucceed(Rs({"sample", "branin", "--olh", "8"}));
  MustSucceed(Rs({"worker", "branin", "--until-idle", "--quiet"}));
  MustSucceed(Rs({"fit", "branin", "--surrogate", "poly", "--response", "f"}));
  MustSucceed(Rs({"study", "create", "--spec", WriteFile("zc.toml", kConstrainedSpec)}));
  // Rename: ids and rows stay, the views follow the name.
  const RunResult rename = Rs({"study", "rename", "branin", "branin.v2"});
  MustSucceed(rename);
  Db db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM v_evaluations_branin_v2"), 8);
  EXPECT_EQ(db.Int("SELECT count(*) FROM sqlite_master WHERE name = 'v_evaluations_branin'"), 0);
  EXPECT_EQ(db.Int("SELECT count(*) FROM surrogate_fit JOIN study USING (study_id) WHERE "
                   "study.name = 'branin.v2'"),
            1);
  MustSucceed(Rs({"query", "branin.v2", "SELECT count(*) FROM v_evaluations"}));
  EXPECT_EQ(Rs({"study", "rename", "branin.v2", "zc"}).exit_code, 1);  // taken
  EXPECT_EQ(Rs({"study", "rename", "branin.v2", "ZC"}).exit_code, 1);  // same views
  EXPECT_EQ(Rs({"study", "rename", "branin.v2", "9bad"}).exit_code, 1);
  // Delete without --yes says what it would remove and changes nothing.
  const RunResult preview = Rs({"study", "delete", "branin.v2"});
  EXPECT_EQ(preview.exit_code, 1);
  EXPECT_NE(preview.out.find("8 evaluation(s), 1 sample(s), 1 fit(s)"), std::string::npos)
      << preview.out;
  EXPECT_EQ(db.Int("SELECT count(*) FROM study"), 2);
  const RunResult del = Rs({"study", "delete", "branin.v2", "--yes"});
  MustSucceed(del);
  EXPECT_EQ(db.Int("SELECT count(*) FROM study"), 1);
  EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation"), 0);
  EXPECT_EQ(db.Int("SELECT count(*) FROM surrogate_fit"), 0);
  EXPECT_EQ(db.Int("SELECT count(*) FROM sqlite_master WHERE name LIKE 'v_%branin%'"), 0);
  EXPECT_GT(db.Int("SELECT count(*) FROM result"), 0);  // shared results stay
  EXPECT_EQ(db.Text("PRAGMA foreign_key_check"), "");
  EXPECT_EQ(db.IntegrityCheck(), "ok");
  MustSucceed(Rs({"query", "zc", "SELECT count(*) FROM v_evaluations"}));
  // Running evaluations block a deletion.
  MustSucceed(Rs({"enqueue", "zc", "--design", "edge"}));
  db.Exec("UPDATE evaluation SET status = 1, lease_expires_at = 1e12");
  const RunResult busy = Rs({"study", "delete", "zc", "--yes"});
  EXPECT_EQ(busy.exit_code, 1);
  EXPECT_NE(busy.err.find("running evaluation(s)"), std::string::npos) << busy.err;
}

// Issue 13, item 4: the sample id `sample` prints is the one `fit --test-sample` takes.
TEST_F(UsabilityCli, SamplePrintsTheIdFitTestSampleTakes) {
  MustSucceed(Rs({"study", "create", "--spec", SourceDir() + "/examples/benchmarks/branin.toml"}));
  MustSucceed(Rs({"study", "create", "--spec", WriteFile("zc.toml", kConstrainedSpec)}));
  MustSucceed(Rs({"sample", "zc", "--olh", "4"}));  // sample id 1, the other study's
  MustSucceed(Rs({"sample", "branin", "--olh", "12"}));
  const RunResult test = Rs({"sample", "branin", "--olh", "6"});
  MustSucceed(test);
  EXPECT_NE(test.out.find("sample 3 of study 'branin' (ordinal 1)"), std::string::npos) << test.out;
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  const RunResult fit = Rs(
      {"fit", "branin", "--surrogate", "poly", "--response", "f", "--test-sample", "3", "--json"});
  MustSucceed(fit);
  EXPECT_EQ(nlohmann::json::parse(fit.out)["test_sample_id"], 3) << fit.out;
  // cancel and retry report as JSON too.
  MustSucceed(Rs({"sample", "branin", "--olh", "3"}));
  const RunResult cancel = Rs({"cancel", "branin", "--json"});
  MustSucceed(cancel);
  EXPECT_EQ(nlohmann::json::parse(cancel.out)["cancelled"], 3) << cancel.out;
  const RunResult retry = Rs({"retry", "branin", "--json"});
  MustSucceed(retry);
  EXPECT_EQ(nlohmann::json::parse(retry.out)["requeued"], 3) << retry.out;
}

// Issue 13, item 4: reports print to stdout (`export` writes files); a non-finite number is null
// in JSON; a share is a fraction wherever it is shown unless its name says percent.
TEST_F(UsabilityCli, ReportsGoToStdoutWithNullForInfinityAndFractionsAsStored) {
  MustSucceed(Rs({"study", "create", "--spec", SourceDir() + "/examples/benchmarks/branin.toml"}));
  MustSucceed(Rs({"sample", "branin", "--olh", "10"}));
  MustSucceed(Rs({"worker", "branin", "--until-idle", "--quiet"}));
  const RunResult fit = Rs({"fit", "branin", "--surrogate", "poly", "--response", "f"});
  MustSucceed(fit);
  // Files beside the database and its -wal and -shm files.
  auto others = [&] {
    int n = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir_.path())) {
      n += entry.path().string().rfind(db_, 0) != 0;
    }
    return n;
  };
  const int before = others();
  const RunResult csv = Rs({"fits", "branin", "--csv"});
  MustSucceed(csv);
  EXPECT_EQ(csv.out.rfind("fit_id,response,", 0), 0u) << csv.out;
  const RunResult json = Rs({"fits", "branin", "--json"});
  MustSucceed(json);
  EXPECT_EQ(others(), before);  // nothing written beside the database
  // `fit` shows the LOO mean error as the fraction `fits` and the store keep, with no % sign.
  const double loo_mean = nlohmann::json::parse(json.out)[0]["loo_mean_error"].get<double>();
  EXPECT_NE(fit.out.find(fmt::format("mean {:.3g}, ", loo_mean)), std::string::npos) << fit.out;
  EXPECT_EQ(fit.out.find('%'), std::string::npos) << fit.out;
  EXPECT_DOUBLE_EQ(Db(db_).Real("SELECT loo_mean_error FROM surrogate_fit"), loo_mean);
  // The ends of a Pareto front have an infinite crowding distance: null in JSON, inf in the table.
  const std::string zdt =
      WriteFile("zdt.toml",
                "[study]\nname = \"zdt\"\nseed = 3\n[problem]\nkind = \"benchmark\"\nfunction = "
                "\"zdt1\"\ndimension = 3\n");
  MustSucceed(Rs({"study", "create", "--spec", zdt}));
  MustSucceed(Rs({"sample", "zdt", "--olh", "12"}));
  MustSucceed(Rs({"worker", "zdt", "--until-idle", "--quiet"}));
  const RunResult pareto = Rs({"pareto", "zdt", "--json"});
  MustSucceed(pareto);
  const nlohmann::json members = nlohmann::json::parse(pareto.out)["members"];
  int nulls = 0;
  for (const auto& member : members) {
    if (member["crowding"].is_null()) {
      ++nulls;
    } else {
      EXPECT_TRUE(member["crowding"].is_number()) << pareto.out;
    }
  }
  EXPECT_GE(nulls, members.size() > 1 ? 2 : 1) << pareto.out;
  const RunResult table = Rs({"pareto", "zdt"});
  MustSucceed(table);
  EXPECT_NE(table.out.find("inf"), std::string::npos) << table.out;
}

}  // namespace
}  // namespace rotorstudy::testing
