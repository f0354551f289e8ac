// `rotorstudy cancel NAME`, `rotorstudy retry NAME`, `rotorstudy db upgrade` and
// `rotorstudy db backup FILE`.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "cli/command_table.h"
#include "store/backup.h"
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

  auto file = std::make_shared<std::string>();
  auto force = std::make_shared<bool>(false);
  auto* backup = command.add_subcommand(
      "backup", "copy the database consistently, also while workers write to it");
  backup->add_option("file", *file, "where to write the copy")->required();
  backup->add_flag("--force", *force, "replace FILE if it exists");
  backup->callback([&options, file, force] {
    // Read-only: a backup never creates, upgrades or changes the source (an older schema too).
    store::ConnectionOptions read_only;
    read_only.read_only = true;
    store::Connection db = store::Connection::Open(options.db_path, read_only);
    store::BackupOptions backup_options;
    backup_options.force = *force;
    auto last = std::chrono::steady_clock::now();
    if (!options.quiet) {
      backup_options.on_progress = [&last](std::int64_t copied, std::int64_t total) {
        const auto now = std::chrono::steady_clock::now();
        if (copied >= total || now - last < std::chrono::seconds(1)) return;
        last = now;
        std::fprintf(stderr, "backup: %lld/%lld pages\n", static_cast<long long>(copied),
                     static_cast<long long>(total));
      };
    }
    const store::BackupSummary s = store::BackupDatabase(db, *file, backup_options);
    std::cout << fmt::format(
        "backed up '{}' to '{}': {} pages of {} bytes ({:.1f} MiB), schema version {}, {} {}, "
        "{} evaluations, {} results\n",
        s.source, s.target, s.pages, s.page_size,
        static_cast<double>(s.pages * s.page_size) / (1024.0 * 1024.0), s.schema_version, s.studies,
        s.studies == 1 ? "study" : "studies", s.evaluations, s.results);
  });
}

}  // namespace rotorstudy::cli
