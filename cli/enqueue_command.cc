// `rotorstudy enqueue NAME --point x1,x2,… | --design NAME | --csv FILE`: enqueues design points
// at every condition of the study. Enqueuing is idempotent; an evaluated identity reuses its
// stored result.
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/command_table.h"
#include "cli/option_range.h"
#include "cli/study_support.h"
#include "cli/table_output.h"
#include "engine/core/errors.h"
#include "store/study_store.h"

namespace rotorstudy::cli {
namespace {

struct EnqueueArgs {
  std::string study;
  std::vector<std::string> points;
  std::vector<std::string> designs;
  std::string csv;
  int priority = 0;
  bool json = false;
};

// Reads a CSV whose header names the design variables (any order; extra columns ignored).
std::vector<DesignVector> ReadPointsCsv(const std::string& path, const DesignSpace& space) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("cannot read '{}'", path));
  std::string line;
  if (!std::getline(in, line)) throw InputError(fmt::format("{}: empty file", path));
  auto split = [](const std::string& text) {
    std::vector<std::string> fields;
    std::stringstream s(text);
    std::string field;
    while (std::getline(s, field, ',')) {
      while (!field.empty() && (field.back() == '\r' || field.back() == ' ')) field.pop_back();
      while (!field.empty() && field.front() == ' ') field.erase(0, 1);
      fields.push_back(field);
    }
    return fields;
  };
  const std::vector<std::string> header = split(line);
  std::vector<int> column_of(space.dimension(), -1);
  for (std::size_t c = 0; c < header.size(); ++c) {
    const int index = space.IndexOf(header[c]);
    if (index >= 0) column_of[static_cast<std::size_t>(index)] = static_cast<int>(c);
  }
  for (std::size_t i = 0; i < column_of.size(); ++i) {
    if (column_of[i] < 0) {
      throw InputError(
          fmt::format("{}:1: no column for design variable '{}'", path, space.variables()[i].name));
    }
  }
  std::vector<DesignVector> points;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \r\t") == std::string::npos) continue;
    const std::vector<std::string> fields = split(line);
    std::vector<double> values(space.dimension());
    for (std::size_t i = 0; i < column_of.size(); ++i) {
      const std::size_t c = static_cast<std::size_t>(column_of[i]);
      char* end = nullptr;
      const std::string field = c < fields.size() ? fields[c] : "";
      values[i] = std::strtod(field.c_str(), &end);
      if (field.empty() || *end != '\0') {
        throw InputError(fmt::format("{}:{}: column '{}': '{}' is not a number", path, line_number,
                                     header[c], field));
      }
    }
    try {
      points.push_back(space.MakeVector(values));
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}:{}: {}", path, line_number, e.what()));
    }
  }
  return points;
}

void Run(const GlobalOptions& options, const EnqueueArgs& args) {
  if (args.points.empty() && args.designs.empty() && args.csv.empty()) {
    throw UsageError("enqueue needs --point, --design or --csv");
  }
  store::Connection db = OpenStore(options);
  const store::StudyRecord study = store::LoadStudy(db, args.study);
  // Validate every point before writing anything.
  std::vector<DesignVector> points;
  for (const auto& text : args.points) {
    problem::ResolvedStudy bare;
    bare.space = study.space;
    points.push_back(problem::ParseDesign(bare, text));
  }
  if (!args.designs.empty()) {
    const problem::ResolvedStudy resolved = ResolveStoredStudy(study);
    for (const auto& name : args.designs) {
      if (!resolved.named_designs.count(name)) {
        std::string names;
        for (const auto& [n, x] : resolved.named_designs) names += (names.empty() ? "" : ", ") + n;
        throw InputError(fmt::format("study '{}' has no design named '{}' (it has: {})", study.name,
                                     name, names.empty() ? "none" : names));
      }
      points.push_back(resolved.named_designs.at(name));
    }
  }
  if (!args.csv.empty()) {
    auto more = ReadPointsCsv(args.csv, study.space);
    points.insert(points.end(), more.begin(), more.end());
  }
  store::EnqueueOptions enqueue;
  enqueue.origin = "enqueue";
  enqueue.priority = args.priority;
  const auto outcomes = store::Enqueue(db, study, points, enqueue);
  TablePrinter table({"evaluation_id", "condition_id", "status", "new", "cached"});
  for (const auto& o : outcomes) {
    table.Add({IntCell(o.evaluation_id), IntCell(o.condition_id),
               TextCell(store::EvalStatusName(o.status)), IntCell(o.created ? 1 : 0),
               IntCell(o.cached ? 1 : 0)});
  }
  if (args.json) {
    table.Print(std::cout, OutputFormat::kJson);
    return;
  }
  int created = 0, cached = 0;
  for (const auto& o : outcomes) {
    created += o.created;
    cached += o.created && o.cached;
  }
  if (outcomes.size() <= 20) table.Print(std::cout, OutputFormat::kTable);
  std::cout << fmt::format(
      "{} evaluation(s): {} new ({} reused from the cache), {} already in "
      "study '{}'\n",
      outcomes.size(), created, cached, outcomes.size() - created, study.name);
}

}  // namespace

void SetupEnqueue(CLI::App& command, GlobalOptions& options) {
  auto args = std::make_shared<EnqueueArgs>();
  command.add_option("name", args->study, "study name")->required();
  command.add_option("--point", args->points, "design vector x1,x2,… in variable order and units");
  command.add_option("--design", args->designs, "a named design (baseline, optimum, center, …)");
  command.add_option("--csv", args->csv, "CSV file whose header names the design variables");
  command.add_option("--priority", args->priority, "queue priority (higher runs first)");
  command.add_flag("--json", args->json, "JSON output");
  SetRanges(command, {{"--priority", IntegerIn(-kMaxPriority, kMaxPriority)}});
  command.callback([&options, args] { Run(options, *args); });
}

}  // namespace rotorstudy::cli
