// `rotorstudy blade modes` behaviour (cli/blade_modes.cc) and the SVG writer (cli/svg_plot.cc),
// called as functions on real files in a temporary directory.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "cli/blade_modes.h"
#include "cli/svg_plot.h"
#include "engine/core/errors.h"

namespace rotorstudy::cli {
namespace {

namespace fs = std::filesystem;

class BladeModesCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rotorstudy_blade_modes_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

TEST_F(BladeModesCli, PrintsTheResultNamesAsJson) {
  BladeModesArgs args;
  args.spec_path = Write("s.toml",
                         "[study]\nname = \"s\"\nseed = 1\n[problem]\nkind = "
                         "\"rotor\"\nconfiguration = 2\nvariant = \"table9.1\"\n");
  args.json = true;
  std::ostringstream out;
  ASSERT_EQ(RunBladeModes(args, out), 0) << out.str();
  const nlohmann::json j = nlohmann::json::parse(out.str());
  // The leading digits of the frequencies as printed (a regression guard of the Table 9.1 blade).
  for (const auto& [key, digits] : {std::pair{"omega_l1", "0.72"}, std::pair{"omega_f1", "1.12"},
                                    std::pair{"omega_t1", "3.26"}}) {
    EXPECT_EQ(j[key].dump().rfind(digits, 0), 0u) << key << "\n" << out.str();
  }
  EXPECT_TRUE(j["freq_a1_hz"].is_number()) << out.str();
  EXPECT_TRUE(j.contains("margin_resonance")) << out.str();
  EXPECT_EQ(j["configuration"], 2);
  EXPECT_EQ(j["variant"], "table9.1");
  bool t2 = false;
  for (const auto& mode : j["modes"]) t2 = t2 || mode["name"] == "t2";
  EXPECT_TRUE(t2) << out.str();
}

TEST_F(BladeModesCli, SweepsTheRotorSpeedAndDrawsAFanPlot) {
  BladeModesArgs args;
  args.spec_path =
      Write("s.toml",
            "[study]\nname = \"s\"\nseed = 1\n[problem]\nkind = \"rotor\"\nconfiguration = 1\n");
  args.rpm = "0:500:100";
  args.plot_path = (dir_ / "fan.svg").string();
  std::ostringstream out;
  ASSERT_EQ(RunBladeModes(args, out), 0);
  EXPECT_NE(out.str().find("frequencies [Hz] against rotor speed"), std::string::npos);
  std::ifstream svg(args.plot_path);
  std::stringstream text;
  text << svg.rdbuf();
  EXPECT_EQ(text.str().rfind("<svg", 0), 0u);
  EXPECT_NE(text.str().find("6/rev"), std::string::npos);
  EXPECT_NE(text.str().find(">l1<"), std::string::npos);
}

TEST_F(BladeModesCli, AnalysesAUsersBladeTable) {
  BladeModesArgs args;
  args.blade_table_path = Write("blade.csv",
                                "r_R,mass_kg_m,ei_flap_nm2,ei_lag_nm2,gj_nm2,ea_n\n"
                                "0.1,6,8000,1e5,6000,3e7\n1.0,5,4000,7e4,4000,3e7\n");
  args.json = true;
  std::ostringstream out;
  ASSERT_EQ(RunBladeModes(args, out), 0) << out.str();
  EXPECT_EQ(nlohmann::json::parse(out.str())["source"], "blade_table") << out.str();
  EXPECT_NE(out.str().find("im_lag_kgm absent"), std::string::npos);
}

TEST_F(BladeModesCli, RejectsBadArguments) {
  BladeModesArgs none;
  std::ostringstream out;
  EXPECT_THROW(RunBladeModes(none, out), UsageError);
  BladeModesArgs both;
  both.blade_table_path = "x.csv";
  both.design = "0.1";
  EXPECT_THROW(RunBladeModes(both, out), UsageError);
  EXPECT_THROW(ParseRpmRange("0:500"), UsageError);
  EXPECT_THROW(ParseRpmRange("100:0:10"), UsageError);
  EXPECT_EQ(ParseRpmRange("0:500:25").step, 25.0);
  BladeModesArgs wrong_kind;
  wrong_kind.spec_path = Write(
      "b.toml",
      "[study]\nname = \"b\"\nseed = 1\n[problem]\nkind = \"benchmark\"\nfunction = \"branin\"\n");
  try {
    RunBladeModes(wrong_kind, out);
    FAIL();
  } catch (const SpecError& e) {
    EXPECT_NE(std::string(e.what()).find("b.toml: problem.kind must be \"rotor\""),
              std::string::npos)
        << e.what();
  }
  BladeModesArgs bad_design;
  bad_design.spec_path =
      Write("c.toml",
            "[study]\nname = \"s\"\nseed = 1\n[problem]\nkind = \"rotor\"\nconfiguration = 2\n");
  bad_design.design = "0.002,0.002";
  EXPECT_THROW(RunBladeModes(bad_design, out), InputError);
}

TEST(SvgPlot, RendersAxesSeriesAndLegend) {
  LinePlot plot;
  plot.title = "t <1>";
  plot.x_label = "x";
  plot.y_label = "y";
  plot.log_y = true;
  PlotSeries s;
  s.name = "error";
  s.x = {1, 2, 4, 8};
  s.y = {1e-1, 1e-2, 1e-3, -1.0};  // the non-positive point is dropped on the log axis
  s.markers = true;
  plot.series.push_back(s);
  const std::string svg = RenderSvg(plot);
  EXPECT_NE(svg.find("t &lt;1&gt;"), std::string::npos);
  EXPECT_NE(svg.find(">error<"), std::string::npos);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find(">0.001<"), std::string::npos);
  EXPECT_EQ(std::count(svg.begin(), svg.end(), '\n') > 10, true);
  EXPECT_THROW(WriteSvgFile(plot, "/nonexistent-dir/x.svg"), InputError);
}

}  // namespace
}  // namespace rotorstudy::cli
