// `rotorstudy eval --plot DIR` plots (cli/eval_plots.cc) from a real rotor evaluation's detail
// JSON: five SVG files for a forward-flight result, none for a skipped design, an error for bad
// JSON, and a disk plot with one sector per azimuth × strip.
#include "cli/eval_plots.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/core/errors.h"
#include "engine/problem/rotor/rotor_evaluator.h"

namespace rotorstudy::cli {
namespace {

namespace fs = std::filesystem;

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int CountOf(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(EvalPlots, WritesHubLoadTipAndDiskPlots) {
  problem::RotorEvaluator e(1, rotor::BaselineVariant::kTable9_1);
  Condition c;
  c.name = "bvi";
  c.parameters = {{"advance_ratio", 0.15}, {"flight_path_angle_deg", 6.5}};
  const EvaluationResult r =
      e.Evaluate(e.problem().configuration().Baseline(), c, Fidelity{"fast", {}});
  ASSERT_TRUE(r.ok()) << r.reason;
  const fs::path dir = fs::temp_directory_path() /
                       ("rotorstudy_eval_plots_" +
                        std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  const std::vector<std::string> files = WriteEvaluationPlots(r.detail_json, dir.string(), "bvi");
  // Hub forces, hub moments, tip deflection, two disk plots, and at the BVI condition the carpet
  // map and the microphone record.
  ASSERT_EQ(files.size(), 7u);
  for (const std::string& f : files) {
    const std::string text = Read(f);
    EXPECT_NE(text.find("<svg"), std::string::npos) << f;
    EXPECT_NE(text.find("</svg>"), std::string::npos) << f;
  }
  EXPECT_NE(Read((dir / "hub_forces.svg").string()).find("F_Z"), std::string::npos);
  const std::string carpet = Read((dir / "carpet_bvispl.svg").string());
  EXPECT_EQ(CountOf(carpet, "<rect x="), 17 * 17 + 1 + 64);  // cells, frame, colour bar
  EXPECT_NE(carpet.find("class=\"disk\""), std::string::npos);
  EXPECT_NE(carpet.find("flight"), std::string::npos);
  EXPECT_NE(Read((dir / "microphone_pressure.svg").string()).find("loading"), std::string::npos);
  fs::remove_all(dir);
  EXPECT_TRUE(
      WriteEvaluationPlots("{\"forward_flight\": {\"status\": \"skipped\"}}", dir.string(), "x")
          .empty());
  EXPECT_THROW(WriteEvaluationPlots("not json", dir.string(), "x"), InputError);
}

TEST(EvalPlots, DiskPlotHasOneSectorPerCell) {
  const std::string svg = RenderDiskSvg({0, 90, 180, 270}, {0.3, 0.6, 0.9},
                                        {{1, 2, 3}, {4, 5, 6}, {-1, -2, -3}, {0, 0, 0}}, "t", "u");
  std::size_t count = 0;
  for (std::size_t p = svg.find("<path"); p != std::string::npos; p = svg.find("<path", p + 1)) {
    ++count;
  }
  EXPECT_EQ(count, 12u);
}

}  // namespace
}  // namespace rotorstudy::cli
