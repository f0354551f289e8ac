// Trailing-edge flaps through the binary (issue 17, item 1): `eval --flap` prescribes the input of
// the spec's [flaps] (by flap name or for every flap) and prints the flap outputs; without flaps
// the flag is refused; [flaps] errors name the field; a study with flaps stores the flap outputs
// as typed columns and its identity differs from the flapless spec's.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_fixture.h"

namespace rotorstudy::testing {

class RotorFlapsCli : public CliTest {};

const char* kHead =
    "[study]\nname = \"flaps\"\nseed = 5\n[problem]\nkind = \"rotor\"\nconfiguration = 1\n"
    "variant = \"table9.1\"\nconditions = [\"bvi\"]\nfidelity = \"fast\"\n";

TEST_F(RotorFlapsCli, EvalFlapSetsTheInputOfTheNamedFlap) {
  const std::string spec =
      WriteFile("f.toml", std::string(kHead) + "[flaps]\nlayout = \"dual-servo\"\n");
  const RunResult r = RunBinary({"eval", "--spec", spec, "--design", "baseline", "--flap", "2c=0.5",
                                 "--flap", "outboard:4c=1,4s=-1", "--json"},
                                {}, dir_.path());
  MustSucceed(r);
  const nlohmann::json out = nlohmann::json::parse(r.out);
  ASSERT_EQ(out["status"], "ok") << r.out;
  // Outboard: 4c = 1, 4s = −1 (the later flag replaces its 2c = 0.5): peak √2; inboard 0.5.
  EXPECT_NEAR(out["outputs"]["flap_peak_deg"].get<double>(), std::sqrt(2.0), 1e-9);
  EXPECT_GT(out["outputs"]["flap_hinge_moment_peak"].get<double>(), 0.0);
  EXPECT_TRUE(out["outputs"].contains("flap_power_w"));
  const RunResult bad = RunBinary(
      {"eval", "--spec", spec, "--design", "baseline", "--flap", "middle:4c=1"}, {}, dir_.path());
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("no flap 'middle' (flaps: inboard, outboard"), std::string::npos)
      << bad.err;
  const RunResult harmonic = RunBinary(
      {"eval", "--spec", spec, "--design", "baseline", "--flap", "6c=1"}, {}, dir_.path());
  EXPECT_NE(harmonic.exit_code, 0);
  EXPECT_NE(harmonic.err.find("N in 2–5"), std::string::npos) << harmonic.err;
}

TEST_F(RotorFlapsCli, FlapWithoutFlapsIsRefusedAndFlapErrorsNameTheField) {
  const std::string plain = WriteFile("p.toml", kHead);
  const RunResult r = RunBinary({"eval", "--spec", plain, "--design", "baseline", "--flap", "4c=1"},
                                {}, dir_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("has no [flaps] section"), std::string::npos) << r.err;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[flaps]\nlayout = \"triple\"\n", "bad.toml:11: flaps.layout: flap layout 'triple'"},
      {"[flaps]\nlayout = \"dual-servo\"\ncentre = [0.8]\n", "flaps.centre: needs 2 values"},
      {"[flaps]\nlayout = \"dual-servo\"\ncentre = [0.72, 0.75]\n", "overlap"},
      {"[flaps]\nlayout = \"plain\"\nchord_fraction = 0.7\n", "chord_fraction = 0.7"},
      {"[flaps]\nlayout = \"plain\"\ninput = \"flap:4x=1\"\n", "flaps.input"},
      {"[flaps]\nlayout = \"plain\"\nspan_r = 0.1\n", "flaps.span_r: unknown key"},
  };
  for (const auto& [text, expected] : cases) {
    const RunResult c =
        Rs({"study", "create", "--spec", WriteFile("bad.toml", std::string(kHead) + text)});
    EXPECT_EQ(c.exit_code, 1) << text;
    EXPECT_NE(c.err.find(expected), std::string::npos) << expected << " in: " << c.err;
  }
}

TEST_F(RotorFlapsCli, StudyWithFlapsStoresTypedFlapOutputs) {
  const std::string spec =
      WriteFile("s.toml", std::string(kHead) + "[flaps]\nlayout = \"plain\"\ninput = \"4s=0.5\"\n");
  MustSucceed(Rs({"study", "create", "--spec", spec}));
  MustSucceed(Rs({"enqueue", "flaps", "--design", "baseline"}));
  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  Db db(db_);
  const std::string row = " FROM v_evaluations_flaps WHERE evaluation_id = 1";
  EXPECT_EQ(db.Text("SELECT status" + row), "done");
  for (const char* column : {"flap_peak_deg", "flap_hinge_moment_peak", "flap_power_w", "j_v"}) {
    EXPECT_EQ(db.Text(fmt::format("SELECT typeof({})", column) + row), "real") << column;
  }
  EXPECT_NEAR(db.Real("SELECT flap_peak_deg" + row), 0.5, 1e-9);
  EXPECT_NE(db.Text("SELECT evaluator_identity FROM study").find("flaps=plain(flap:plain:"),
            std::string::npos);
}

}  // namespace rotorstudy::testing
