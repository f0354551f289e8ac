// `ego run` and the spec's initial sample (issue 15): the study is topped up to the initial
// count by an OLH that augments the designs it already holds (named designs count and stay),
// a study with more designs than asked is used as it is, `--initial 0` starts from exactly what
// the study holds and warns when the models have too few points, and the top-up is a recorded
// decision that a killed run resumes bit for bit.
#include <gtest/gtest.h>

#include "tests/cli_ego/ego_fixture.h"

namespace rotorstudy::testing {

class InitialSampleCli : public EgoCli {
 protected:
  // The Branin study (initial_samples = 10) with one design enqueued by hand, not evaluated.
  void CreateWithOneDesign() {
    MustSucceed(Rs({"study", "create", "--spec", BraninSpec()}));
    MustSucceed(Rs({"enqueue", "branin-ego", "--point", "2.5,7.5"}));
  }
  // Designs in iteration 0's history.
  long long FirstHistory() {
    return Db(db_).Int("SELECT history_size FROM ego_iteration WHERE iteration = 0");
  }
};

TEST_F(InitialSampleCli, OneExistingDesignIsToppedUpByAnAugmentingOlh) {
  CreateWithOneDesign();
  const RunResult run = Rs({"ego", "run", "branin-ego", "--max-iterations", "1"});
  MustSucceed(run);
  EXPECT_NE(run.err.find("initial designs: 1 existing + 9 drawn (OLH augment, seed 0x"),
            std::string::npos)
      << run.err;
  Db db(db_);
  EXPECT_EQ(db.Int("SELECT count(*) FROM sample"), 1);
  EXPECT_EQ(db.Text("SELECT generator FROM sample"), "olh-ese-augment");
  EXPECT_EQ(db.Int("SELECT size FROM sample"), 9);
  EXPECT_EQ(FirstHistory(), 10);
  // The hand-made design is part of the run's initial history and was evaluated.
  EXPECT_EQ(db.Int("SELECT count(*) FROM v_evaluations_branin_ego WHERE origin = 'enqueue' AND "
                   "status = 'done' AND x1 = 2.5 AND x2 = 7.5"),
            1);
  // The drawn designs augment it: none lands in the hand-made design's row or column of the
  // 10-level Latin hypercube (x1 in [-5, 10], x2 in [0, 15]; cells 0.1 wide in the unit cube).
  EXPECT_EQ(db.Int("SELECT count(*) FROM v_evaluations_branin_ego WHERE origin = 'sample' AND "
                   "(CAST((x1 + 5) / 1.5 AS INTEGER) = 5 OR CAST(x2 / 1.5 AS INTEGER) = 5)"),
            0);
}

TEST_F(InitialSampleCli, MoreDesignsThanAskedAreUsedAsTheyAre) {
  MustSucceed(Rs({"study", "create", "--spec", BraninSpec()}));
  MustSucceed(Rs({"sample", "branin-ego", "--olh", "14"}));
  const RunResult run = Rs({"ego", "run", "branin-ego", "--max-iterations", "1"});
  MustSucceed(run);
  EXPECT_NE(run.err.find("initial designs: 14 existing (the run asks for 10; none drawn)"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM sample"), 1);
  EXPECT_EQ(FirstHistory(), 14);
}

TEST_F(InitialSampleCli, InitialFlagOverridesTheSpec) {
  CreateWithOneDesign();
  const RunResult run = Rs({"ego", "run", "branin-ego", "--max-iterations", "1", "--initial", "6"});
  MustSucceed(run);
  EXPECT_NE(run.err.find("initial designs: 1 existing + 5 drawn"), std::string::npos) << run.err;
  EXPECT_EQ(FirstHistory(), 6);
}

TEST_F(InitialSampleCli, InitialZeroStartsFromWhatTheStudyHoldsAndWarnsOnce) {
  CreateWithOneDesign();
  const RunResult run = Rs({"ego", "run", "branin-ego", "--max-iterations", "2", "--initial", "0"});
  MustSucceed(run);
  EXPECT_NE(run.err.find("initial designs: 1 existing (initial samples 0: none drawn)"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM sample"), 0);
  EXPECT_EQ(FirstHistory(), 1);
  const std::string warning = "warning: iteration 0: the models have 1 usable design(s) for 2";
  const auto first = run.err.find(warning);
  EXPECT_NE(first, std::string::npos) << run.err;
  // Once per run, even when the next iteration is still short of points.
  EXPECT_EQ(run.err.find("usable design(s)", first + warning.size()), std::string::npos) << run.err;
}

TEST_F(InitialSampleCli, AnEmptyStudyGetsTenPerDimensionByDefault) {
  MustSucceed(Rs({"study", "create", "--spec",
                  WriteFile("default.toml",
                            "[study]\nname = \"branin-ego\"\nseed = 5\n[problem]\nkind = "
                            "\"benchmark\"\nfunction = \"branin\"\n[ego]\nbatch = 2\n")}));
  const RunResult run = Rs({"ego", "run", "branin-ego", "--max-iterations", "1"});
  MustSucceed(run);
  EXPECT_NE(run.err.find("initial designs: 0 existing + 20 drawn (optimal Latin hypercube"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(Db(db_).Text("SELECT generator FROM sample"), "olh-ese");
  EXPECT_EQ(FirstHistory(), 20);
}

TEST_F(InitialSampleCli, KilledAfterTheTopUpResumesBitIdentically) {
  CreateWithOneDesign();
  MustSucceed(Rs({"ego", "run", "branin-ego", "--quiet", "--max-iterations", "2"}));
  const std::string reference = Signature();
  ASSERT_GE(LineCount(reference), 6);
  for (const char* stage : {"proposing:0", "enqueued:0"}) {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db_ + suffix);
    CreateWithOneDesign();
    const RunResult killed = Rs({"ego", "run", "branin-ego", "--quiet", "--max-iterations", "2"},
                                {{"ROTORSTUDY_EGO_CRASH", stage}});
    EXPECT_EQ(killed.exit_code, 86) << stage << ": " << killed.err;
    MustSucceed(Rs({"ego", "resume", "branin-ego", "--quiet"}));
    EXPECT_EQ(Signature(), reference) << stage;
    EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM sample"), 1) << stage;
  }
}

}  // namespace rotorstudy::testing
