// `rotorstudy pareto NAME [--objectives a,b] [--reference r1,r2] [--plot front.svg] [--json]`:
// the Pareto set of a study's actual feasible evaluations (every design, from every sample, EGO
// run and enqueue, merged and filtered), recorded with its hypervolume and reference point.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/pareto_service.h"
#include "cli/command_table.h"
#include "cli/common_options.h"
#include "cli/option_range.h"
#include "cli/pareto_plot.h"
#include "cli/svg_plot.h"
#include "cli/table_output.h"
#include "engine/core/errors.h"
#include "engine/sbo/pareto/pareto_set.h"

namespace rotorstudy::cli {
namespace {

struct ParetoArgs {
  app::ParetoRequest request;
  std::string plot;
  bool json = false;
};

void Run(const GlobalOptions& options, const ParetoArgs& args) {
  RequireSvgPlotFile(args.plot);
  const app::ParetoOutcome out = app::ComputeParetoSet(options.db_path, args.request);
  const store::StudyRecord& study = out.study;
  const sbo::ParetoSet& set = out.set;
  const Eigen::MatrixXd& objectives = out.objectives;
  const int m = static_cast<int>(out.objective_labels.size());
  std::vector<std::string> columns = {"evaluation_id"};
  for (const auto& label : out.objective_labels) columns.push_back(label);
  for (const auto& v : study.space.variables()) columns.push_back(v.name);
  columns.push_back("crowding");
  columns.push_back("contribution");
  TablePrinter table(columns);
  for (const app::ParetoMember& member : out.members) {
    const int row = member.row;
    std::vector<store::Cell> cells = {IntCell(member.evaluation_id)};
    for (int k = 0; k < m; ++k) cells.push_back(RealCell(objectives(row, k)));
    for (double x : out.designs[static_cast<std::size_t>(row)].values()) {
      cells.push_back(RealCell(x));
    }
    // A front's two ends have an infinite crowding distance: "inf" in the table, null in JSON
    // (a number field; docs/cli.md).
    cells.push_back(RealCell(member.crowding));
    cells.push_back(RealCell(member.contribution));
    table.Add(std::move(cells));
  }
  const nlohmann::json reference_json(
      std::vector<double>(out.reference.data(), out.reference.data() + m));
  if (!args.plot.empty()) {
    WriteSvgFile(ParetoFrontPlot(out), args.plot);
  }
  if (args.json) {
    nlohmann::ordered_json reference_point = nlohmann::ordered_json::array();
    for (int k = 0; k < m; ++k) reference_point.push_back(JsonCell(RealCell(out.reference(k))));
    const nlohmann::ordered_json document = {{"pareto_set_id", out.pareto_set_id},
                                             {"objectives", out.objective_labels},
                                             {"reference_point", reference_point},
                                             {"reference_rule", out.reference_rule},
                                             {"hypervolume", JsonCell(RealCell(set.hypervolume))},
                                             {"members", table.Json()}};
    std::cout << DumpJson(document) << "\n";
    return;
  }
  std::cout << fmt::format(
      "Pareto set {} of study '{}': {} of {} feasible designs, hypervolume "
      "{:.6g} w.r.t. {} ({})\n",
      out.pareto_set_id, study.name, set.members.size(), out.usable_count, set.hypervolume,
      reference_json.dump(), out.reference_rule);
  table.Print(std::cout, OutputFormat::kTable);
}

}  // namespace

void SetupPareto(CLI::App& command, GlobalOptions& options) {
  auto args = std::make_shared<ParetoArgs>();
  command.add_option("name", args->request.study, "study name")->required();
  command
      .add_option("--objectives", args->request.objectives,
                  "outputs (or output@condition), e.g. f1,f2")
      ->delimiter(',');
  command
      .add_option(
          "--reference", args->request.reference,
          "hypervolume reference point (default: the spec's [ego] reference_point, else the "
          "latest EGO run's, else nadir + 10 % of the range)")
      ->delimiter(',');
  command.add_option("--plot", args->plot, "write the front (first two objectives) as SVG");
  command.add_flag("--json", args->json, "JSON output");
  SetRanges(command, {{"--reference", RealIn({})}});
  command.callback([&options, args] { Run(options, *args); });
}

}  // namespace rotorstudy::cli
