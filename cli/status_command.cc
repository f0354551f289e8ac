// `rotorstudy status NAME`: counts by status, throughput, ETA, running claims and failures with
// their reasons.
#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "app/study_status.h"
#include "cli/command_table.h"
#include "cli/table_output.h"
#include "engine/core/design_space.h"

namespace rotorstudy::cli {
namespace {

void Run(const GlobalOptions& options, const std::string& name, bool json) {
  const app::StudyStatus status = app::LoadStudyStatus(options.db_path, name);
  const store::StudyRecord& study = status.study;
  const long long total = status.total, queued = status.queued, running = status.running,
                  done = status.done, failed = status.failed, cancelled = status.cancelled,
                  cached = status.cached;
  const double window = status.window_s, rate = status.rate_per_s, eta = status.eta_s,
               mean_wall = status.mean_wall_time_s;

  TablePrinter failures({"count", "reason"});
  for (const auto& f : status.failures) failures.Add({IntCell(f.count), TextCell(f.reason)});
  TablePrinter running_table({"evaluation_id", "worker", "host", "attempt", "lease_remaining_s"});
  for (const auto& c : status.running_claims) {
    running_table.Add({IntCell(c.evaluation_id), TextCell(c.worker), TextCell(c.host),
                       IntCell(c.attempt), RealCell(c.lease_remaining_s)});
  }

  if (json) {
    const auto number = [](double x) {
      return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
    };
    const nlohmann::ordered_json out = {
        {"study", study.name},
        {"total", total},
        {"queued", queued},
        {"running", running},
        {"done", done},
        {"failed", failed},
        {"cancelled", cancelled},
        {"cached", cached},
        {"rate_per_s", number(rate)},
        {"eta_s", eta >= 0 ? number(eta) : nlohmann::ordered_json(nullptr)},
        {"mean_wall_time_s", number(mean_wall)},
        {"failures", failures.Json()},
        {"running_claims", running_table.Json()}};
    std::cout << DumpJson(out) << "\n";
    return;
  }
  std::cout << fmt::format("study {}: {} evaluations\n", study.name, total);
  std::cout << fmt::format(
      "  queued {}  running {}  done {} ({} from cache)  failed {}  "
      "cancelled {}\n",
      queued, running, done, cached, failed, cancelled);
  if (rate > 0) {
    std::cout << fmt::format("  rate {:.3g}/s over the last {:.0f} s", rate, window);
    if (queued + running > 0) std::cout << fmt::format(", ETA {:.0f} s", eta);
    std::cout << "\n";
  } else if (queued + running > 0) {
    std::cout << "  rate unknown (nothing finished in the last 10 minutes); start `rotorstudy "
                 "worker`\n";
  }
  if (mean_wall > 0) std::cout << fmt::format("  mean evaluation time {:.3g} s\n", mean_wall);
  if (running_table.size() > 0) {
    std::cout << "\nrunning\n";
    running_table.Print(std::cout, OutputFormat::kTable);
  }
  if (failures.size() > 0) {
    std::cout << "\nfailures by reason\n";
    failures.Print(std::cout, OutputFormat::kTable);
  }
}

}  // namespace

void SetupStatus(CLI::App& command, GlobalOptions& options) {
  auto name = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  command.add_option("name", *name, "study name")->required();
  command.add_flag("--json", *json, "JSON output");
  command.callback([&options, name, json] { Run(options, *name, *json); });
}

}  // namespace rotorstudy::cli
