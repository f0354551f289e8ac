// `rotorstudy active sequential` (issue 18, items 1 and 4) through the binary at the fast level:
// a tiny flapped rotor study's best evaluation and its baseline are evaluated without flaps, with
// undeflected flaps and under vibration+power HHC at two W_α in companion studies (never in the
// study), the table's numbers are those the companion studies store (read back with `query`),
// the percentages are against the baseline without flaps, and every run, member and the link to
// the passive parent are in v_active_runs. A study without [flaps] is refused in one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_fixture.h"

namespace rotorstudy::testing {
namespace {

class ActiveSequentialCli : public CliTest {
 protected:
  // One JSON row of `query STUDY SQL --json`.
  nlohmann::json QueryRows(const std::string& study, const std::string& sql) {
    const RunResult r = Rs({"query", study, sql, "--json"});
    MustSucceed(r);
    return nlohmann::json::parse(r.out);
  }
};

const char* kSpec =
    "[study]\nname = \"seq\"\nseed = 7\n[problem]\nkind = \"rotor\"\nconfiguration = 1\n"
    "variant = \"table9.1\"\nobjectives = [\"j_v\"]\nconditions = [\"bvi\"]\nfidelity = "
    "\"fast\"\n[noise]\nenabled = false\n[flaps]\nlayout = \"dual-servo\"\n";

double At(const nlohmann::json& row, const char* name) {
  return row.at(name).is_null() ? NAN : row.at(name).get<double>();
}

TEST_F(ActiveSequentialCli, HhcOnThePassiveOptimumInCompanionStudiesRecordedInSql) {
  MustSucceed(Rs({"study", "create", "--spec", WriteFile("seq.toml", kSpec)}));
  // A second feasible design: the baseline's 15 wall thicknesses (1.47864 mm) thinner, no
  // non-structural mass; evaluation 1, so the baseline is evaluation 2.
  std::string thinner;
  for (int i = 0; i < 15; ++i) thinner += "0.00145,";
  MustSucceed(Rs({"enqueue", "seq", "--point", thinner + "0,0"}));
  MustSucceed(Rs({"enqueue", "seq", "--design", "baseline"}));
  MustSucceed(Rs({"worker", "--until-idle", "--quiet", "--jobs", "2"}));
  const nlohmann::json own = QueryRows("seq", "SELECT count(*) AS n FROM v_evaluations");
  ASSERT_EQ(own.size(), 1u);
  const nlohmann::json feasible = QueryRows(
      "seq", "SELECT evaluation_id, j_v FROM v_evaluations WHERE feasible = 1 ORDER BY j_v");
  ASSERT_EQ(feasible.size(), 2u) << feasible.dump();
  // The first run's passive optimum: the thinner design, named by its evaluation id.
  const long long parent = 1;
  const nlohmann::json parent_row =
      QueryRows("seq", "SELECT j_v FROM v_evaluations WHERE evaluation_id = 1");

  const RunResult run =
      Rs({"active", "sequential", "seq", "--from-evaluation", "1", "--control", "vibration+power",
          "--w-alpha", "0,1", "--updates", "2", "--jobs", "2", "--json"});
  MustSucceed(run);
  const nlohmann::json report = nlohmann::json::parse(run.out);
  EXPECT_EQ(report["parent_evaluation_id"].get<long long>(), parent);
  EXPECT_EQ(report["control"], "vibration+power");
  EXPECT_EQ(report["companion_studies"],
            nlohmann::json::array({"seq.no-flaps", "seq.flaps-undeflected",
                                   "seq.hhc.vibration-power.w0", "seq.hhc.vibration-power.w1"}));
  const nlohmann::json& rows = report["rows"];
  ASSERT_EQ(rows.size(), 8u);  // 2 designs x (no flaps, undeflected, 2 W_alpha)
  // The seed's table order: baseline, baseline with undeflected flaps, optimum, optimum with
  // undeflected flaps, then the controlled rows.
  const char* order[][2] = {{"baseline", "no_flaps"}, {"baseline", "flaps_undeflected"},
                            {"optimum", "no_flaps"},  {"optimum", "flaps_undeflected"},
                            {"baseline", "hhc"},      {"baseline", "hhc"},
                            {"optimum", "hhc"},       {"optimum", "hhc"}};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i]["design"], order[i][0]) << i;
    EXPECT_EQ(rows[i]["treatment"], order[i][1]) << i;
    ASSERT_EQ(rows[i]["status"], "ok") << rows[i].dump();
  }
  // The study itself is untouched.
  EXPECT_EQ(QueryRows("seq", "SELECT count(*) AS n FROM v_evaluations"), own);

  // Every number of the table is the stored evaluation's, and each member is linked to the run
  // and to the passive parent in v_active_runs.
  const double base_j_v = At(rows[0], "j_v"), base_j_p = At(rows[0], "j_p");
  for (const auto& row : rows) {
    const long long id = row["evaluation_id"].get<long long>();
    const nlohmann::json stored =
        QueryRows(row["companion_study"].get<std::string>(),
                  "SELECT * FROM v_evaluations WHERE evaluation_id = " + std::to_string(id));
    ASSERT_EQ(stored.size(), 1u) << row.dump();
    EXPECT_DOUBLE_EQ(At(stored[0], "j_v"), At(row, "j_v")) << row.dump();
    EXPECT_DOUBLE_EQ(At(stored[0], "j_p"), At(row, "j_p")) << row.dump();
    // Without flaps the study has no flap outputs, and the table shows none.
    const double peak = At(row, "flap_peak_deg");
    if (!stored[0].contains("flap_peak_deg") || stored[0]["flap_peak_deg"].is_null()) {
      EXPECT_TRUE(std::isnan(peak)) << row.dump();
    } else {
      EXPECT_DOUBLE_EQ(At(stored[0], "flap_peak_deg"), peak) << row.dump();
    }
    EXPECT_EQ(stored[0]["origin"], "active");
    // Percent against the baseline without flaps (names with "percent", docs/cli.md).
    EXPECT_NEAR(At(row, "j_v_change_percent"), 100.0 * (At(row, "j_v") - base_j_v) / base_j_v,
                1e-9);
    EXPECT_NEAR(At(row, "j_p_change_percent"), 100.0 * (At(row, "j_p") - base_j_p) / base_j_p,
                1e-9);
    const nlohmann::json link = QueryRows(
        "seq",
        "SELECT run_id, study, parent_evaluation_id, control, design, treatment, w_alpha, "
        "companion_study, j_v FROM v_active_runs WHERE evaluation_id = " +
            std::to_string(id) + " AND design = '" + row["design"].get<std::string>() + "'");
    ASSERT_EQ(link.size(), 1u) << row.dump();
    EXPECT_EQ(link[0]["run_id"], report["run_id"]);
    EXPECT_EQ(link[0]["study"], "seq");
    EXPECT_EQ(link[0]["parent_evaluation_id"].get<long long>(), parent);
    EXPECT_EQ(link[0]["control"], "vibration+power");
    EXPECT_EQ(link[0]["treatment"], row["treatment"]);
    EXPECT_EQ(link[0]["w_alpha"], row["w_alpha"]);
    EXPECT_EQ(link[0]["companion_study"], row["companion_study"]);
    EXPECT_DOUBLE_EQ(At(link[0], "j_v"), At(row, "j_v"));
  }
  // The optimum with undeflected flaps is the parent's evaluation again (same spec and evaluator:
  // answered by the stored result), so its j_v is the study's.
  EXPECT_DOUBLE_EQ(At(rows[3], "j_v"), At(parent_row[0], "j_v"));
  EXPECT_NE(At(rows[3], "j_v"), At(rows[1], "j_v"));  // two designs
  // Undeflected flaps do not move; W_alpha = 1 controls vibration alone, which HHC lowers from
  // the undeflected flaps' value (hhc_cli_test's claim, here through the sequential command).
  EXPECT_EQ(At(rows[3], "flap_peak_deg"), 0.0);
  EXPECT_EQ(rows[7]["w_alpha"], 1.0);
  EXPECT_GT(At(rows[7], "flap_peak_deg"), 0.0);
  EXPECT_LT(At(rows[7], "j_v"), At(rows[3], "j_v"));
  const nlohmann::json members =
      QueryRows("seq",
                "SELECT count(*) AS n, count(DISTINCT w_alpha) AS w FROM v_active_runs "
                "WHERE treatment = 'hhc'");
  EXPECT_EQ(members[0]["n"], 4);
  EXPECT_EQ(members[0]["w"], 2);

  // Again with "best": the study's lowest feasible j_v, a second run whose evaluations are all
  // stored (the first run evaluated both designs in every companion).
  const RunResult again =
      Rs({"active", "sequential", "seq", "--from-evaluation", "best", "--control",
          "vibration+power", "--w-alpha", "0,1", "--updates", "2", "--json"});
  MustSucceed(again);
  const nlohmann::json second = nlohmann::json::parse(again.out);
  EXPECT_EQ(second["run_id"], 2);
  EXPECT_EQ(second["parent_evaluation_id"], feasible[0]["evaluation_id"]);
  EXPECT_EQ(second["enqueued"], 0);
  // The table, with --jobs 0 (only enqueue): a third run, W_alpha 1 alone.
  const RunResult table = Rs({"active", "sequential", "seq", "--control", "vibration+power",
                              "--w-alpha", "1", "--updates", "2", "--jobs", "0"});
  MustSucceed(table);
  EXPECT_NE(table.out.find("active sequential run 3 of study 'seq'"), std::string::npos)
      << table.out;
  EXPECT_NE(table.out.find("0 evaluation(s) enqueued"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("j_v_change_percent"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("optimum, HHC W_alpha 1"), std::string::npos) << table.out;
  EXPECT_EQ(QueryRows("seq", "SELECT count(DISTINCT run_id) AS n FROM v_active_runs")[0]["n"], 3);
}

TEST_F(ActiveSequentialCli, RefusesAStudyWithoutFlapsAndAnotherControl) {
  MustSucceed(Rs({"study", "create", "--spec",
                  WriteFile("p.toml",
                            "[study]\nname = \"plain\"\nseed = 5\n[problem]\nkind = \"rotor\"\n"
                            "configuration = 1\nconditions = [\"bvi\"]\nfidelity = \"fast\"\n")}));
  const RunResult r = Rs({"active", "sequential", "plain", "--control", "vibration+noise"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("study 'plain' has no [flaps] section"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const RunResult bad = Rs({"active", "sequential", "plain", "--control", "vibration"});
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("--control: 'vibration' must be one of vibration+noise, vibration+power"),
            std::string::npos)
      << bad.err;
  // vibration+noise needs the noise model; the flapped study "seq" of kSpec has it disabled.
  MustSucceed(Rs({"study", "create", "--spec", WriteFile("seq.toml", kSpec)}));
  const RunResult quiet = Rs({"active", "sequential", "seq", "--control", "vibration+noise"});
  EXPECT_EQ(quiet.exit_code, 1) << quiet.err;
  EXPECT_NE(quiet.err.find("vibration+noise control needs the noise model"), std::string::npos)
      << quiet.err;
  const RunResult from = Rs(
      {"active", "sequential", "seq", "--control", "vibration+power", "--from-evaluation", "x1"});
  EXPECT_EQ(from.exit_code, 2) << from.err;
  EXPECT_NE(from.err.find("--from-evaluation: 'x1' must be an evaluation id or best"),
            std::string::npos)
      << from.err;
  const RunResult w =
      Rs({"active", "sequential", "plain", "--control", "vibration+noise", "--w-alpha", "0.5,2"});
  EXPECT_EQ(w.exit_code, 2) << w.err;
}

}  // namespace
}  // namespace rotorstudy::testing
