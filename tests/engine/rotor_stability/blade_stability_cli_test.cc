// `rotorstudy blade stability` behaviour (cli/blade_stability.cc), called as a function on real
// files in a temporary directory: the result names in JSON, the root-locus sweep and plot, and
// argument errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "cli/blade_stability.h"
#include "engine/core/errors.h"

namespace rotorstudy::cli {
namespace {

namespace fs = std::filesystem;

class BladeStabilityCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rotorstudy_blade_stability_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    spec_ = (dir_ / "s.toml").string();
    std::ofstream(spec_) << "[study]\nname = \"s\"\nseed = 1\n[problem]\nkind = "
                            "\"rotor\"\nconfiguration = 1\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string spec_;
};

TEST_F(BladeStabilityCli, PrintsTheMarginAndEveryModeAsJson) {
  BladeStabilityArgs args;
  args.spec_path = spec_;
  args.json = true;
  std::ostringstream out;
  ASSERT_EQ(RunBladeStability(args, out), 0) << out.str();
  const nlohmann::json j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j["status"], "ok");
  // The leading digits as printed (a regression guard of the configuration-1 blade).
  EXPECT_EQ(j["stability_margin"].dump().rfind("-0.00", 0), 0u) << out.str();
  EXPECT_EQ(j["collective_deg"].dump().rfind("8.", 0), 0u) << out.str();
  EXPECT_EQ(j["critical_mode"], "l2");
  std::set<std::string> names;
  for (const auto& mode : j["modes"]) {
    names.insert(mode["name"].get<std::string>());
    EXPECT_TRUE(mode.contains("re_quasi_steady")) << out.str();
  }
  EXPECT_TRUE(names.count("l1") && names.count("a1")) << out.str();
}

TEST_F(BladeStabilityCli, SweepsThrustAndDrawsTheRootLocus) {
  BladeStabilityArgs args;
  args.spec_path = spec_;
  args.ct = "0.02:0.06:0.02";
  args.plot_path = (dir_ / "locus.svg").string();
  std::ostringstream out;
  ASSERT_EQ(RunBladeStability(args, out), 0) << out.str();
  const std::string s = out.str();
  EXPECT_NE(s.find("root locus, RFA"), std::string::npos) << s;
  EXPECT_NE(s.find("   0.060"), std::string::npos) << s;
  EXPECT_NE(s.find("feasible"), std::string::npos) << s;
  std::ifstream svg(args.plot_path);
  std::stringstream text;
  text << svg.rdbuf();
  EXPECT_NE(text.str().find("<svg"), std::string::npos);
  EXPECT_NE(text.str().find("l2 RFA"), std::string::npos);
}

TEST_F(BladeStabilityCli, RejectsABadSweepAndAMissingSpec) {
  BladeStabilityArgs args;
  args.spec_path = spec_;
  args.ct = "0.1:0.01:0.01";
  std::ostringstream out;
  EXPECT_THROW(RunBladeStability(args, out), UsageError);
  args.ct = "a:b:c";
  EXPECT_THROW(RunBladeStability(args, out), UsageError);
  args.ct.clear();
  args.spec_path.clear();
  EXPECT_THROW(RunBladeStability(args, out), UsageError);
}

}  // namespace
}  // namespace rotorstudy::cli
