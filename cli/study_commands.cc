// `rotorstudy study create|list|show`.
#include <fmt/format.h>

#include <iostream>

#include "app/study_catalog.h"
#include "cli/command_table.h"
#include "cli/table_output.h"

namespace rotorstudy::cli {
namespace {

void Create(const GlobalOptions& options, const std::string& spec_path, bool json) {
  const app::CreatedStudy created = app::CreateStudyFromSpec(options.db_path, spec_path);
  if (json) {
    std::cout << DumpJson({{"id", created.id}, {"name", created.name}}) << "\n";
    return;
  }
  std::string objectives;
  for (const auto& o : created.objectives) objectives += (objectives.empty() ? "" : ", ") + o;
  std::cout << fmt::format(
      "created study '{}' (id {}): {} problem, {} design variables, {} "
      "outputs, objectives {}, {} condition(s), seed {}\n",
      created.name, created.id, created.kind, created.variables, created.outputs, objectives,
      created.conditions, created.seed);
}

void List(const GlobalOptions& options, bool json) {
  TablePrinter table(
      {"study", "kind", "total", "queued", "running", "done", "failed", "cancelled"});
  for (const auto& s : app::ListStudies(options.db_path)) {
    table.Add({TextCell(s.name), TextCell(s.kind), IntCell(s.total), IntCell(s.queued),
               IntCell(s.running), IntCell(s.done), IntCell(s.failed), IntCell(s.cancelled)});
  }
  table.Print(std::cout, json ? OutputFormat::kJson : OutputFormat::kTable);
}

void Show(const GlobalOptions& options, const std::string& name, bool json) {
  const app::StudyOverview overview = app::ShowStudy(options.db_path, name);
  const store::StudyRecord& study = overview.study;
  const auto& samples = overview.samples;
  const store::StudyProgress& progress = overview.progress;
  TablePrinter variables({"position", "name", "lower", "upper", "units", "description"});
  const auto& vars = study.space.variables();
  for (std::size_t i = 0; i < vars.size(); ++i) {
    variables.Add({IntCell(static_cast<long long>(i)), TextCell(vars[i].name),
                   RealCell(vars[i].lower), RealCell(vars[i].upper), TextCell(vars[i].units),
                   TextCell(vars[i].description)});
  }
  TablePrinter outputs({"name", "role", "units", "description"});
  for (const auto& o : study.outputs) {
    outputs.Add({TextCell(o.spec.name), TextCell(o.role), TextCell(o.spec.units),
                 TextCell(o.spec.description)});
  }
  TablePrinter conditions({"name", "parameters"});
  for (const auto& c : study.conditions) {
    std::string parameters;
    for (const auto& [k, v] : c.condition.parameters) {
      parameters += fmt::format("{}{} = {}", parameters.empty() ? "" : ", ", k, v);
    }
    conditions.Add({TextCell(c.condition.name), TextCell(parameters)});
  }
  // sample_id is what v_evaluations.sample_id and `fit --test-sample` use; ordinal counts per
  // study.
  TablePrinter sample_table(
      {"sample_id", "ordinal", "generator", "seed", "size", "phi_p", "min_distance"});
  for (const auto& s : samples) {
    sample_table.Add({IntCell(s.id), IntCell(s.ordinal), TextCell(ToString(s.generator)),
                      TextCell(fmt::format("{:#018x}", s.seed)), IntCell(s.size),
                      s.phi_p ? RealCell(*s.phi_p) : NullCell(),
                      s.min_distance ? RealCell(*s.min_distance) : NullCell()});
  }
  if (json) {
    const nlohmann::ordered_json out = {{"id", study.id},
                                        {"name", study.name},
                                        {"kind", study.kind},
                                        {"description", study.description},
                                        {"seed", study.seed},
                                        {"evaluator", study.evaluator_identity},
                                        {"fidelity", study.fidelity},
                                        {"max_attempts", study.max_attempts},
                                        {"spec_path", study.spec_path},
                                        {"design_variables", variables.Json()},
                                        {"outputs", outputs.Json()},
                                        {"conditions", conditions.Json()},
                                        {"samples", sample_table.Json()},
                                        {"progress",
                                         {{"total", progress.total},
                                          {"queued", progress.queued},
                                          {"running", progress.running},
                                          {"done", progress.done},
                                          {"failed", progress.failed},
                                          {"cancelled", progress.cancelled}}}};
    std::cout << DumpJson(out) << "\n";
    return;
  }
  std::cout << fmt::format("study      {} (id {})\nkind       {}\n", study.name, study.id,
                           study.kind);
  if (!study.description.empty()) std::cout << fmt::format("about      {}\n", study.description);
  std::cout << fmt::format(
      "seed       {}\nevaluator  {}\nfidelity   {}\nattempts   {} per "
      "evaluation\nspec       {}\n",
      study.seed, study.evaluator_identity, study.fidelity, study.max_attempts, study.spec_path);
  std::cout << fmt::format(
      "progress   {} evaluations: {} queued, {} running, {} done, {} "
      "failed, {} cancelled\n\ndesign variables\n",
      progress.total, progress.queued, progress.running, progress.done, progress.failed,
      progress.cancelled);
  variables.Print(std::cout, OutputFormat::kTable);
  std::cout << "\noutputs\n";
  outputs.Print(std::cout, OutputFormat::kTable);
  std::cout << "\nconditions\n";
  conditions.Print(std::cout, OutputFormat::kTable);
  if (!samples.empty()) {
    std::cout << "\nsamples\n";
    sample_table.Print(std::cout, OutputFormat::kTable);
  }
}

std::string Footprint(const app::StudyFootprint& f) {
  return fmt::format(
      "{} evaluation(s), {} sample(s), {} fit(s), {} EGO run(s), {} Pareto set(s), {} "
      "optimization run(s), {} sensitivity run(s)",
      f.evaluations, f.samples, f.fits, f.ego_runs, f.pareto_sets, f.optimization_runs,
      f.sensitivity_runs);
}

void Delete(GlobalOptions& options, const std::string& name, bool yes) {
  if (!yes) {
    const app::StudyFootprint f = app::StudyDeletionPreview(options.db_path, name);
    std::cout << fmt::format(
        "study delete {} would remove the study and its {} (the design points and results other "
        "studies share stay); add --yes to delete\n",
        name, Footprint(f));
    options.exit_code = 1;
    return;
  }
  const app::StudyFootprint f = app::DeleteStudy(options.db_path, name);
  std::cout << fmt::format("deleted study '{}' and its {}\n", name, Footprint(f));
}

}  // namespace

void SetupStudy(CLI::App& command, GlobalOptions& options) {
  command.require_subcommand(1);
  auto* create = command.add_subcommand("create", "create a study from a TOML spec");
  auto spec_path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  create->add_option("--spec", *spec_path, "study spec (TOML)")->required();
  create->add_flag("--json", *json, "print the new study's id and name as JSON");
  create->callback([&options, spec_path, json] { Create(options, *spec_path, *json); });

  auto* list = command.add_subcommand("list", "list studies with their progress");
  auto list_json = std::make_shared<bool>(false);
  list->add_flag("--json", *list_json, "JSON output");
  list->callback([&options, list_json] { List(options, *list_json); });

  auto* show = command.add_subcommand("show", "show a study's spec, variables, outputs, samples");
  auto name = std::make_shared<std::string>();
  auto show_json = std::make_shared<bool>(false);
  show->add_option("name", *name, "study name")->required();
  show->add_flag("--json", *show_json, "JSON output");
  show->callback([&options, name, show_json] { Show(options, *name, *show_json); });

  auto* del = command.add_subcommand("delete", "delete a study and everything recorded for it");
  auto del_name = std::make_shared<std::string>();
  auto yes = std::make_shared<bool>(false);
  del->add_option("name", *del_name, "study name")->required();
  del->add_flag("--yes", *yes, "really delete (without it: say what would be removed, exit 1)");
  del->callback([&options, del_name, yes] { Delete(options, *del_name, *yes); });

  auto* rename = command.add_subcommand("rename", "rename a study (and its views)");
  auto old_name = std::make_shared<std::string>(), new_name = std::make_shared<std::string>();
  rename->add_option("name", *old_name, "study name")->required();
  rename->add_option("new_name", *new_name, "its new name")->required();
  rename->callback([&options, old_name, new_name] {
    app::RenameStudy(options.db_path, *old_name, *new_name);
    std::cout << fmt::format("renamed study '{}' to '{}' (views v_evaluations_{}, v_best_{})\n",
                             *old_name, *new_name, app::StudySlug(*new_name),
                             app::StudySlug(*new_name));
  });
}

}  // namespace rotorstudy::cli
