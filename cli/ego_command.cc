// `rotorstudy ego run|resume|status NAME`: the flags of the stored EGO driver (app/ego_driver.h)
// and what it reports.
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/ego_convergence.h"
#include "app/ego_driver.h"
#include "app/ego_status.h"
#include "app/stop_request.h"
#include "app/worker_loop.h"
#include "cli/command_table.h"
#include "cli/common_options.h"
#include "cli/option_range.h"
#include "cli/report/convergence_plot.h"
#include "cli/table_output.h"
#include "engine/core/errors.h"

namespace rotorstudy::cli {
namespace {

nlohmann::ordered_json SummaryJson(const app::EgoRunSummary& s) {
  nlohmann::ordered_json best = nullptr;
  if (!s.pareto && s.found_feasible) {
    nlohmann::ordered_json below = nlohmann::ordered_json::array();
    for (const double base : s.baseline_values) {
      below.push_back(100.0 * (base - s.best_value) / std::abs(base));
    }
    best = {{"objective", s.objective},
            {"value", s.best_value},
            {"evaluation_id", s.best_evaluation},
            {"percent_below_baseline", below}};
  }
  return {{"study", s.study},
          {"run", s.ordinal},
          {"iterations", s.iterations},
          {"stop_reason", s.interrupted_by ? nlohmann::ordered_json(nullptr)
                                           : nlohmann::ordered_json(s.stop_reason)},
          {"stop_message", s.interrupted_by ? nlohmann::ordered_json(nullptr)
                                            : nlohmann::ordered_json(s.stop_message)},
          {"interrupted_by", s.interrupted_by
                                 ? nlohmann::ordered_json(app::SignalName(s.interrupted_by))
                                 : nlohmann::ordered_json(nullptr)},
          {"resume_command", s.interrupted_by
                                 ? nlohmann::ordered_json("rotorstudy ego resume " + s.study)
                                 : nlohmann::ordered_json(nullptr)},
          {"pareto", s.pareto},
          {"hypervolume", s.hypervolume && std::isfinite(*s.hypervolume)
                              ? nlohmann::ordered_json(*s.hypervolume)
                              : nlohmann::ordered_json(nullptr)},
          {"best", best}};
}

int RunEgo(const GlobalOptions& options, app::EgoDriverOptions args, bool json) {
  args.db_path = options.db_path;
  args.quiet = options.quiet;
  const app::EgoRunSummary s = app::RunEgoDriver(args);
  if (json) {
    std::cout << SummaryJson(s).dump() << "\n";
    return s.interrupted_by ? 128 + s.interrupted_by : 0;
  }
  if (s.interrupted_by) {
    std::cout << fmt::format(
        "ego run {} of study '{}' interrupted by {} after {} iteration(s); `rotorstudy ego resume "
        "{}` continues it with the same decisions\n",
        s.ordinal, s.study, app::SignalName(s.interrupted_by), s.iterations, s.study);
    return 128 + s.interrupted_by;
  }
  std::cout << fmt::format("ego run {} of study '{}' stopped after {} iteration(s): {} ({})\n",
                           s.ordinal, s.study, s.iterations, s.stop_message, s.stop_reason);
  if (s.pareto) {
    if (s.hypervolume) {
      std::cout << fmt::format(
          "hypervolume of the feasible evaluations: {:.6g} (`rotorstudy pareto "
          "{}` prints the front)\n",
          *s.hypervolume, s.study);
    }
    return 0;
  }
  if (!s.found_feasible) {
    std::cout << "no feasible design was found\n";
    return 0;
  }
  std::cout << fmt::format("best feasible {} = {:.6g} (evaluation {})", s.objective, s.best_value,
                           s.best_evaluation);
  for (const double base : s.baseline_values) {
    std::cout << fmt::format("; {:.1f} % below the baseline's {:.6g}",
                             100.0 * (base - s.best_value) / std::abs(base), base);
  }
  std::cout << "\n";
  return 0;
}

void Status(const GlobalOptions& options, const std::string& name, bool json,
            const std::string& plot) {
  RequireSvgPlotFile(plot);
  const app::EgoStatus status = app::LoadEgoStatus(options.db_path, name);
  if (!plot.empty()) {
    const std::string svg = RenderConvergenceSvg(app::LoadEgoConvergence(options.db_path, name));
    std::ofstream out(plot, std::ios::binary);
    if (!(out << svg)) throw InputError(fmt::format("cannot write the plot file '{}'", plot));
    if (!json && !options.quiet) std::cerr << "convergence plot written to " << plot << "\n";
  }
  const auto& study = status.study;
  const auto& runs = status.runs;
  TablePrinter table({"run", "iteration", "state", "w", "batch", "best_before", "best_value",
                      "improved", "max_expected_improvement", "done", "failed", "status"});
  auto real = [](const std::optional<double>& x) { return x ? RealCell(*x) : NullCell(); };
  for (const app::EgoProgressRow& r : status.iterations) {
    table.Add({IntCell(r.run), IntCell(r.iteration), TextCell(r.state), real(r.w),
               IntCell(r.batch_size), real(r.best_before), real(r.best_value),
               r.improved ? IntCell(*r.improved) : NullCell(), real(r.max_expected_improvement),
               IntCell(r.done), IntCell(r.failed), TextCell(r.proposal_status)});
  }
  if (json) {
    auto number = [](const std::optional<double>& x) {
      return x && std::isfinite(*x) ? nlohmann::ordered_json(*x) : nlohmann::ordered_json(nullptr);
    };
    nlohmann::ordered_json out = {{"study", study.name},
                                  {"runs", nlohmann::ordered_json::array()},
                                  {"iterations", nlohmann::ordered_json::array()}};
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const bool interrupted = status.progress[i] == app::EgoRunProgress::kInterrupted;
      out["runs"].push_back(
          {{"run", runs[i].ordinal},
           {"state", ToString(status.progress[i])},
           {"stop_reason", runs[i].stop_reason},
           {"stop_message", runs[i].stop_message},
           {"elapsed_s", runs[i].elapsed_s},
           {"driver", status.progress[i] == app::EgoRunProgress::kRunning
                          ? nlohmann::ordered_json(status.driver)
                          : nlohmann::ordered_json(nullptr)},
           {"resume_command", interrupted
                                  ? nlohmann::ordered_json("rotorstudy ego resume " + study.name)
                                  : nlohmann::ordered_json(nullptr)}});
    }
    for (const app::EgoProgressRow& r : status.iterations) {
      out["iterations"].push_back({{"run", r.run},
                                   {"iteration", r.iteration},
                                   {"state", r.state},
                                   {"w", number(r.w)},
                                   {"batch", r.batch_size},
                                   {"best_before", number(r.best_before)},
                                   {"best_value", number(r.best_value)},
                                   {"improved", r.improved ? nlohmann::ordered_json(*r.improved)
                                                           : nlohmann::ordered_json(nullptr)},
                                   {"max_expected_improvement", number(r.max_expected_improvement)},
                                   {"done", r.done},
                                   {"failed", r.failed},
                                   {"status", r.proposal_status}});
    }
    std::cout << out.dump() << "\n";
    return;
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    std::string what = r.stop_message.empty() ? "" : ": " + r.stop_message;
    if (status.progress[i] == app::EgoRunProgress::kRunning) {
      what = " (driver: " + status.driver + ")";
    } else if (status.progress[i] == app::EgoRunProgress::kInterrupted) {
      what = fmt::format(": no driver holds the study; `rotorstudy ego resume {}` continues it",
                         study.name);
    }
    std::cout << fmt::format("run {}: {}{} ({:.1f} s of driver time)\n", r.ordinal,
                             ToString(status.progress[i]), what, r.elapsed_s);
  }
  table.Print(std::cout, OutputFormat::kTable);
}

}  // namespace

void SetupEgo(CLI::App& command, GlobalOptions& options) {
  command.require_subcommand(1);
  for (const char* verb : {"run", "resume"}) {
    const bool resume = std::string(verb) == "resume";
    auto* sub = command.add_subcommand(
        verb, resume ? "continue a study's interrupted EGO run" : "start an EGO run on a study");
    auto args = std::make_shared<app::EgoDriverOptions>();
    auto json = std::make_shared<bool>(false);
    args->resume = resume;
    sub->add_flag("--json", *json, "JSON summary (progress still goes to stderr)");
    sub->add_option("name", args->study, "study name")->required();
    sub->add_option("--jobs,-j", args->jobs,
                    "worker processes the driver runs itself (0: rely on external workers)")
        ->capture_default_str();
    if (!resume) {
      sub->add_option("--batch", args->overrides.batch, "designs per iteration (Np)");
      sub->add_option("--max-iterations", args->overrides.max_iterations, "EGO iterations at most");
      sub->add_option("--max-evaluations", args->overrides.max_evaluations,
                      "evaluations at most, initial sample included");
      sub->add_option("--initial", args->overrides.initial_samples,
                      "initial designs: the study is topped up to N by an augmenting OLH "
                      "(default: the spec's initial_samples, else 10 d; 0: use what it holds)");
      sub->add_option("--variant", args->overrides.variant, "weif | ei | ga-updating");
      sub->add_option("--w-schedule", args->overrides.w_schedule,
                      "WEIF weights, each until an iteration fails to improve")
          ->delimiter(',');
      sub->add_option("--weight", args->overrides.weight,
                      "weighted-sum W of the first objective (multi_objective = weighted-sum)");
      sub->add_option("--wall-time", args->overrides.wall_time_s, "stop after this many seconds");
    }
    // The flags' ranges: the spec's [ego] ranges (problem::EgoLimits), checked while parsing.
    using problem::EgoLimits;
    SetRanges(*sub, {{"--jobs", IntegerIn(0, app::kMaxJobs)}});
    if (!resume) {
      SetRanges(*sub, {{"--batch", IntegerIn(1, EgoLimits::kMaxBatch)},
                       {"--max-iterations", IntegerIn(1, EgoLimits::kMaxIterations)},
                       {"--max-evaluations", IntegerIn(0, EgoLimits::kMaxEvaluations)},
                       {"--initial", IntegerIn(0, EgoLimits::kMaxInitialSamples, "points")},
                       {"--w-schedule", RealIn({0.0, 1.0})},
                       {"--weight", RealIn({0.0, 1.0})},
                       {"--wall-time", RealIn({0.0, EgoLimits::kMaxWallTimeSeconds}, "seconds")}});
    }
    sub->callback([&options, args, json] { options.exit_code = RunEgo(options, *args, *json); });
  }
  auto* status =
      command.add_subcommand("status", "per iteration: best value, max EI, w, evaluations");
  auto name = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  status->add_option("name", *name, "study name")->required();
  status->add_flag("--json", *json, "JSON output");
  auto plot = std::make_shared<std::string>();
  status->add_option("--plot", *plot,
                     "write the convergence plot (best feasible value, w and the largest "
                     "criterion against designs evaluated) as SVG");
  status->callback([&options, name, json, plot] { Status(options, *name, *json, *plot); });
}

}  // namespace rotorstudy::cli
