// `rotorstudy status NAME`: counts by status, throughput, ETA, running claims and failures with
// their reasons.
#include <fmt/format.h>

#include <iostream>

#include "cli/command_table.h"
#include "cli/table_output.h"
#include "store/study_store.h"

namespace rotorstudy::cli {
namespace {

void Run(const GlobalOptions& options, const std::string& name, bool json) {
  store::Connection db = OpenStore(options, StoreAccess::kRead);
  const store::StudyRecord study = store::LoadStudy(db, name);
  store::Statement counts = db.Prepare(
      "SELECT count(*), coalesce(sum(status = 0), 0), coalesce(sum(status = 1), 0), "
      "coalesce(sum(status = 2), 0), coalesce(sum(status = 3), 0), coalesce(sum(status = 4), 0), "
      "coalesce(sum(status = 2 AND cached), 0), "
      // Throughput over the last ten minutes of finished evaluations, in the database's clock.
      "coalesce(sum(status IN (2, 3) AND finished_at > ((julianday('now') - 2440587.5) * 86400.0 "
      "- 600)), 0), min(CASE WHEN status IN (2, 3) AND finished_at > ((julianday('now') - "
      "2440587.5) * 86400.0 - 600) THEN finished_at END), ((julianday('now') - 2440587.5) * "
      "86400.0), avg(CASE WHEN status = 2 AND NOT cached THEN (SELECT wall_time_s FROM result r "
      "WHERE r.result_id = evaluation.result_id) END) FROM evaluation WHERE study_id = ?");
  counts.Bind(1, study.id);
  counts.Step();
  const long long total = counts.Int(0), queued = counts.Int(1), running = counts.Int(2),
                  done = counts.Int(3), failed = counts.Int(4), cancelled = counts.Int(5),
                  cached = counts.Int(6), recent = counts.Int(7);
  const double now = counts.Double(9);
  const double window = counts.IsNull(8) ? 0.0 : now - counts.Double(8);
  const double rate = recent > 1 && window > 0 ? static_cast<double>(recent) / window : 0.0;
  const double mean_wall = counts.IsNull(10) ? 0.0 : counts.Double(10);
  const double eta = rate > 0 ? static_cast<double>(queued + running) / rate : -1.0;

  TablePrinter failures({"count", "reason"});
  store::Statement reasons = db.Prepare(
      "SELECT count(*), coalesce(error, '(no reason recorded)') FROM evaluation WHERE study_id = "
      "? AND status = 3 GROUP BY error ORDER BY count(*) DESC, error LIMIT 10");
  reasons.Bind(1, study.id);
  while (reasons.Step()) failures.Add({IntCell(reasons.Int(0)), TextCell(reasons.Text(1))});

  TablePrinter running_table({"evaluation_id", "worker", "host", "attempt", "lease_remaining_s"});
  store::Statement claims = db.Prepare(
      "SELECT evaluation_id, worker, host, attempts, lease_expires_at - ((julianday('now') - "
      "2440587.5) * 86400.0) FROM evaluation WHERE study_id = ? AND status = 1 ORDER BY "
      "evaluation_id LIMIT 20");
  claims.Bind(1, study.id);
  while (claims.Step()) {
    running_table.Add({IntCell(claims.Int(0)), TextCell(claims.Text(1)), TextCell(claims.Text(2)),
                       IntCell(claims.Int(3)), RealCell(claims.Double(4))});
  }

  if (json) {
    std::cout << fmt::format(
        "{{\"study\": {}, \"total\": {}, \"queued\": {}, \"running\": {}, \"done\": {}, "
        "\"failed\": {}, \"cancelled\": {}, \"cached\": {}, \"rate_per_s\": {}, "
        "\"eta_s\": {}, \"mean_wall_time_s\": {}, \"failures\": ",
        JsonString(study.name), total, queued, running, done, failed, cancelled, cached,
        FormatExact(rate), eta >= 0 ? FormatExact(eta) : "null", FormatExact(mean_wall));
    failures.Print(std::cout, OutputFormat::kJson);
    std::cout << ", \"running_claims\": ";
    running_table.Print(std::cout, OutputFormat::kJson);
    std::cout << "}\n";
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
