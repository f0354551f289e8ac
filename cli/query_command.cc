// `rotorstudy query NAME "SQL"` (read-only, with the study's views as v_evaluations and v_best)
// and `rotorstudy export NAME --csv FILE | --json FILE` (the rows of v_evaluations).
#include <fmt/format.h>

#include <fstream>
#include <iostream>

#include "cli/command_table.h"
#include "cli/table_output.h"
#include "engine/core/errors.h"
#include "store/query.h"
#include "store/queue.h"
#include "store/schema.h"

namespace rotorstudy::cli {
namespace {

void Query(const GlobalOptions& options, const std::string& study, const std::string& sql, bool csv,
           bool json) {
  {
    // Refuses a missing or empty file; expired leases go back to the queue "whenever any command
    // looks".
    store::Connection db = OpenStore(options, StoreAccess::kRead);
  }
  store::Connection db = store::OpenReadOnlyForQuery(options.db_path, study);
  if (csv) {
    bool header = false;
    const auto columns = store::RunQuery(db, sql, [&](const auto& cols, const auto& row) {
      if (!header) {
        WriteCsvHeader(std::cout, cols);
        header = true;
      }
      WriteCsvRow(std::cout, row);
    });
    if (!header) WriteCsvHeader(std::cout, columns);
    return;
  }
  std::unique_ptr<TablePrinter> table;
  const auto columns = store::RunQuery(db, sql, [&](const auto& cols, const auto& row) {
    if (!table) table = std::make_unique<TablePrinter>(cols);
    table->Add(row);
  });
  if (!table) table = std::make_unique<TablePrinter>(columns);
  table->Print(std::cout, json ? OutputFormat::kJson : OutputFormat::kTable);
}

void Export(const GlobalOptions& options, const std::string& study, const std::string& csv_path,
            const std::string& json_path) {
  if (csv_path.empty() == json_path.empty())
    throw UsageError("export needs one of --csv FILE or --json FILE");
  { store::Connection db = OpenStore(options); }
  store::Connection db = store::OpenReadOnlyForQuery(options.db_path, study);
  const std::string path = csv_path.empty() ? json_path : csv_path;
  const std::string temporary = path + ".partial";
  std::ofstream out(temporary, std::ios::binary);
  if (!out) throw InputError(fmt::format("cannot write '{}'", path));
  long long rows = 0;
  const bool as_csv = !csv_path.empty();
  bool first = true;
  const auto columns = store::RunQuery(db, "SELECT * FROM v_evaluations ORDER BY evaluation_id",
                                       [&](const auto& cols, const auto& row) {
                                         if (as_csv) {
                                           if (first) WriteCsvHeader(out, cols);
                                           WriteCsvRow(out, row);
                                         } else {
                                           out << (first ? "[\n " : ",\n ");
                                           WriteJsonObject(out, cols, row);
                                         }
                                         first = false;
                                         ++rows;
                                         if (!options.quiet && rows % 20000 == 0)
                                           std::fprintf(stderr, "export: %lld rows\n", rows);
                                       });
  if (first) {
    if (as_csv) {
      WriteCsvHeader(out, columns);
    } else {
      out << "[";
    }
  }
  if (!as_csv) out << (first ? "]\n" : "\n]\n");
  out.close();
  if (!out) throw InputError(fmt::format("writing '{}' failed", path));
  // The file appears whole or not at all.
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    throw InputError(fmt::format("cannot rename '{}' to '{}'", temporary, path));
  }
  std::cout << fmt::format("exported {} evaluations of study '{}' to {}\n", rows, study, path);
}

}  // namespace

void SetupQuery(CLI::App& command, GlobalOptions& options) {
  auto study = std::make_shared<std::string>();
  auto sql = std::make_shared<std::string>();
  auto csv = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  command.add_option("name", *study, "study whose views v_evaluations and v_best the SQL sees")
      ->required();
  command.add_option("sql", *sql, "one read-only SQL statement")->required();
  auto* csv_flag = command.add_flag("--csv", *csv, "CSV output");
  command.add_flag("--json", *json, "JSON output")->excludes(csv_flag);
  command.callback(
      [&options, study, sql, csv, json] { Query(options, *study, *sql, *csv, *json); });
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
