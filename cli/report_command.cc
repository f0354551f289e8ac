// `rotorstudy report NAME --html FILE [--watch [SECONDS]]`: the study's self-contained HTML
// report (cli/report/html_report.h). With --watch the file is rewritten every SECONDS (default
// 10) while the study has queued or running evaluations, then once more, and the command exits.
#include <fmt/format.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "app/report_service.h"
#include "cli/command_table.h"
#include "cli/option_range.h"
#include "cli/report/html_report.h"
#include "engine/core/errors.h"

namespace rotorstudy::cli {
namespace {

struct ReportArgs {
  std::string name;
  std::string html;
  double watch_s = 10.0;
  bool watch = false;
};

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// Through a partial file renamed into place, so a browser reloading it never sees half a page.
void WriteReport(const GlobalOptions& options, const ReportArgs& args) {
  const app::StudyReport report = app::LoadStudyReport(options.db_path, args.name);
  const std::string html = RenderReportHtml(report, UtcNow());
  const std::string partial = args.html + ".partial";
  {
    std::ofstream out(partial, std::ios::binary);
    if (!out) throw InputError(fmt::format("cannot write the report '{}'", args.html));
    out << html;
    if (!out) throw InputError(fmt::format("writing the report '{}' failed", args.html));
  }
  std::error_code ec;
  std::filesystem::rename(partial, args.html, ec);
  if (ec)
    throw InputError(fmt::format("cannot write the report '{}': {}", args.html, ec.message()));
  if (!options.quiet) {
    std::cerr << fmt::format("report of study '{}' written to {} ({} evaluations, {} done)\n",
                             report.status.study.name, args.html, report.status.total,
                             report.status.done);
  }
}

void Run(const GlobalOptions& options, const ReportArgs& args) {
  if (args.html.empty()) throw UsageError("report needs --html FILE");
  WriteReport(options, args);
  if (!args.watch) return;
  while (app::StudyHasOpenEvaluations(options.db_path, args.name)) {
    std::this_thread::sleep_for(std::chrono::duration<double>(args.watch_s));
    WriteReport(options, args);
  }
  WriteReport(options, args);  // once more: the last evaluations' results
}

}  // namespace

void SetupReport(CLI::App& command, GlobalOptions& options) {
  auto args = std::make_shared<ReportArgs>();
  command.add_option("name", args->name, "study name")->required();
  command.add_option("--html", args->html, "the HTML file to write")->required();
  auto* watch = command
                    .add_option("--watch", args->watch_s,
                                "rewrite every SECONDS (default 10) while evaluations are queued "
                                "or running, then once more")
                    ->expected(0, 1)
                    ->default_str("10");
  SetRanges(command, {{"--watch", RealIn({0.1, 86400.0})}});
  command.callback([&options, args, watch] {
    args->watch = watch->count() > 0;
    Run(options, *args);
  });
}

}  // namespace rotorstudy::cli
