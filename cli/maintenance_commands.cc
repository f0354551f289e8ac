// `rotorstudy cancel NAME`, `rotorstudy retry NAME` and `rotorstudy db upgrade`.
#include <fmt/format.h>

#include <iostream>

#include "cli/command_table.h"
#include "store/queue.h"
#include "store/schema.h"
#include "store/study_store.h"

namespace rotorstudy::cli {

void SetupCancel(CLI::App& command, GlobalOptions& options) {
  auto name = std::make_shared<std::string>();
  auto running = std::make_shared<bool>(false);
  command.add_option("name", *name, "study name")->required();
  command.add_flag(
      "--running", *running,
      "also cancel running evaluations (their workers stop them at the next lease renewal)");
  command.callback([&options, name, running] {
    store::Connection db = OpenStore(options);
    const store::StudyRecord study = store::LoadStudy(db, *name);
    const int count = store::CancelEvaluations(db, study.id, *running);
    std::cout << fmt::format("cancelled {} evaluation(s) of study '{}'\n", count, study.name);
  });
}

void SetupRetry(CLI::App& command, GlobalOptions& options) {
  auto name = std::make_shared<std::string>();
  command.add_option("name", *name, "study name")->required();
  command.callback([&options, name] {
    store::Connection db = OpenStore(options);
    const store::StudyRecord study = store::LoadStudy(db, *name);
    const int count = store::RetryEvaluations(db, study.id);
    std::cout << fmt::format("requeued {} failed or cancelled evaluation(s) of study '{}'\n", count,
                             study.name);
  });
}

void SetupDb(CLI::App& command, GlobalOptions& options) {
  command.require_subcommand(1);
  auto* upgrade = command.add_subcommand("upgrade", "apply the migrations this binary has");
  upgrade->callback([&options] {
    // Upgrades an existing file (an empty one gets the whole schema); never creates one.
    store::ConnectionOptions existing;
    existing.create = false;
    store::Connection db = store::Connection::Open(options.db_path, existing);
    const store::UpgradeSummary summary = store::Upgrade(db);
    if (summary.applied == 0) {
      std::cout << fmt::format("{}: schema version {} is current\n", options.db_path,
                               summary.to_version);
    } else {
      std::cout << fmt::format("{}: upgraded schema from version {} to {} ({} migration(s))\n",
                               options.db_path, summary.from_version, summary.to_version,
                               summary.applied);
    }
  });
}

}  // namespace rotorstudy::cli
