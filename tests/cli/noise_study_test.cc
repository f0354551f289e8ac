// A noise/vibration study through the binary (issue 16 item 4): the Ch. X example spec, scaled
// down (fast fidelity, a small OLH, one EGO iteration, a threshold the fast level's carpet
// reaches), runs through sample, workers, `ego run` with j_v and j_n as objectives, and `pareto`;
// the acoustics are typed columns of the study's view, j_n usable as an objective.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/cli/cli_fixture.h"

namespace rotorstudy::testing {

class NoiseStudyCli : public CliTest {};

std::string ScaledChapter10Spec(double threshold_db) {
  std::ifstream in(SourceDir() + "/examples/rotor/chapter10_noise_vibration.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
  };
  replace("fidelity = \"standard\"", "fidelity = \"fast\"");
  replace("threshold_db = 110.0", fmt::format("threshold_db = {}", threshold_db));
  replace("initial_samples = 200", "initial_samples = 8");
  replace("batch = 20", "batch = 2");
  replace("max_iterations = 10", "max_iterations = 1\nmin_iterations = 1");
  return s;
}

TEST_F(NoiseStudyCli, Chapter10ExampleRunsThroughEgoAndPareto) {
  // fast has no wake: its carpet stays far below 110 dB. The threshold goes 6 dB below the
  // baseline's loudest point, so that J_N has a range over the sample.
  const RunResult baseline =
      Rs({"eval", "--spec", WriteFile("probe.toml", ScaledChapter10Spec(110)), "--design",
          "baseline", "--json"});
  MustSucceed(baseline);
  const double loudest =
      nlohmann::json::parse(baseline.out)["outputs"]["bvispl_max_db"].get<double>();
  const std::string spec = WriteFile("ch10.toml", ScaledChapter10Spec(loudest - 6.0));
  MustSucceed(Rs({"study", "create", "--spec", spec}));
  MustSucceed(Rs({"enqueue", "chapter10-noise-vibration", "--design", "baseline"}));
  MustSucceed(Rs({"ego", "run", "chapter10-noise-vibration", "--quiet"}));
  Db db(db_);
  const std::string view = "v_evaluations_chapter10_noise_vibration";
  for (const char* column : {"j_n", "j_n_smooth", "bvispl_max_db", "bvispl_max_x", "bvispl_max_y",
                             "bvispl_mic_db", "nh06", "nh17"}) {
    EXPECT_EQ(
        db.Text(fmt::format("SELECT typeof({}) FROM {} WHERE evaluation_id = 1", column, view)),
        "real")
        << column;
  }
  // Every design whose forward flight ran has its acoustics.
  EXPECT_EQ(db.Int(fmt::format("SELECT count(*) FROM {} WHERE forward_flight_evaluated = 1 AND "
                               "j_n IS NULL",
                               view)),
            0);
  EXPECT_GE(db.Int(fmt::format("SELECT count(*) FROM {} WHERE j_n > 0", view)), 2);
  EXPECT_EQ(db.Int("SELECT count(*) FROM ego_iteration"), 1);
  const RunResult pareto =
      Rs({"pareto", "chapter10-noise-vibration", "--plot", dir_.File("front.svg"), "--json"});
  MustSucceed(pareto);
  EXPECT_NE(pareto.out.find("\"hypervolume\""), std::string::npos);
  EXPECT_GE(db.Int("SELECT count(*) FROM v_pareto"), 1);
  // Members are non-dominated in (j_v, j_n) among the feasible evaluations.
  EXPECT_EQ(db.Int(fmt::format(
                "SELECT count(*) FROM v_pareto m JOIN {0} a ON a.evaluation_id = m.evaluation_id "
                "JOIN {0} b ON b.status = 'done' AND b.feasible = 1 AND b.j_v <= a.j_v AND "
                "b.j_n <= a.j_n AND (b.j_v < a.j_v OR b.j_n < a.j_n)",
                view)),
            0);
}

}  // namespace rotorstudy::testing
