// `rotorstudy query NAME "SQL"` (read-only, with the study's views as v_evaluations and v_best,
// rows streamed, a time limit) and `rotorstudy export NAME --csv FILE | --json FILE` (the rows of
// v_evaluations, written whole or not at all, never over the database's own files).
#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>

#include "app/study_query.h"
#include "cli/command_table.h"
#include "cli/table_output.h"
#include "engine/core/errors.h"
#include "engine/core/option_check.h"

namespace rotorstudy::cli {
namespace {

constexpr double kMaxTimeoutS = 86400.0;

void Query(const GlobalOptions& options, const std::string& study, const std::string& sql, bool csv,
           bool json, double timeout_s) {
  if (!(timeout_s > 0.0 && timeout_s <= kMaxTimeoutS)) {
    throw UsageError(FlagMessage(
        "--timeout", OptionValue(timeout_s),
        "is not in " + IntervalText("0", fmt::format("{}", kMaxTimeoutS), true, false, "seconds")));
  }
  store::Connection db = app::OpenStudyQuery(options.db_path, study);
  const OutputFormat format =
      csv ? OutputFormat::kCsv : (json ? OutputFormat::kJson : OutputFormat::kTable);
  std::optional<RowWriter> writer;
  try {
    const auto columns =
        app::RunStudyQuery(db, sql, timeout_s, [&](const auto& cols, const auto& row) {
          if (!writer) writer.emplace(std::cout, format, cols);
          writer->Add(row);
        });
    if (!writer) writer.emplace(std::cout, format, columns);
  } catch (const app::QueryTimeoutError&) {
    std::cout.flush();
    throw InputError(
        fmt::format("query ran longer than --timeout {} s and was interrupted", timeout_s));
  }
  writer->Finish();
}

void Export(const GlobalOptions& options, const std::string& study, const std::string& csv_path,
            const std::string& json_path) {
  if (csv_path.empty() == json_path.empty())
    throw UsageError("export needs one of --csv FILE or --json FILE");
  store::Connection db = app::OpenStudyQuery(options.db_path, study);
  const std::string path = csv_path.empty() ? json_path : csv_path;
  app::RefuseExportTarget(db, path);
  // Written to <path>.partial-<pid> and renamed into place: the file appears whole or not at
  // all, and a failure (a full disk, the file size limit) removes the partial file.
  app::PartialFile partial(path);
  std::ofstream out(partial.path(), std::ios::binary | std::ios::trunc);
  // The first failed write's errno, read right after it (ofstream keeps only a flag).
  const auto check = [&] {
    if (out) return;
    const int error = errno;
    throw InputError(fmt::format("cannot write '{}': {}", path,
                                 error != 0 ? std::strerror(error) : "write failed"));
  };
  check();
  long long rows = 0;
  const bool as_csv = !csv_path.empty();
  bool first = true;
  const auto columns = app::ForEachEvaluationRow(db, [&](const auto& cols, const auto& row) {
    errno = 0;
    if (as_csv) {
      if (first) WriteCsvHeader(out, cols);
      WriteCsvRow(out, row);
    } else {
      out << (first ? "[\n " : ",\n ");
      WriteJsonObject(out, cols, row);
    }
    check();
    first = false;
    ++rows;
    if (!options.quiet && rows % 20000 == 0) std::fprintf(stderr, "export: %lld rows\n", rows);
  });
  if (first) {
    if (as_csv) {
      WriteCsvHeader(out, columns);
    } else {
      out << "[";
    }
  }
  if (!as_csv) out << (first ? "]\n" : "\n]\n");
  errno = 0;
  out.flush();
  check();
  errno = 0;
  out.close();
  check();
  partial.Commit();
  std::cout << fmt::format("exported {} evaluations of study '{}' to {}\n", rows, study, path);
}

}  // namespace

void SetupQuery(CLI::App& command, GlobalOptions& options) {
  auto study = std::make_shared<std::string>();
  auto sql = std::make_shared<std::string>();
  auto csv = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  auto timeout = std::make_shared<double>(60.0);
  command.add_option("name", *study, "study whose views v_evaluations and v_best the SQL sees")
      ->required();
  command.add_option("sql", *sql, "one read-only SQL statement")->required();
  auto* csv_flag = command.add_flag("--csv", *csv, "CSV output");
  command.add_flag("--json", *json, "JSON output")->excludes(csv_flag);
  command
      .add_option("--timeout", *timeout,
                  "interrupt the statement after this many seconds of running (0 < S <= 86400)")
      ->capture_default_str();
  command.callback([&options, study, sql, csv, json, timeout] {
    Query(options, *study, *sql, *csv, *json, *timeout);
  });
}

void SetupExport(CLI::App& command, GlobalOptions& options) {
  auto study = std::make_shared<std::string>();
  auto csv = std::make_shared<std::string>();
  auto json = std::make_shared<std::string>();
  command.add_option("name", *study, "study name")->required();
  command.add_option("--csv", *csv, "write CSV to this file");
  command.add_option("--json", *json, "write JSON to this file");
  command.callback([&options, study, csv, json] { Export(options, *study, *csv, *json); });
}

}  // namespace rotorstudy::cli
