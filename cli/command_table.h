// The one command table: every top-level command with its one-line summary and the function
// that declares its options and handler on a CLI11 subcommand.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "cli/context.h"

namespace rotorstudy::cli {

struct CommandEntry {
  const char* name;
  const char* summary;
  std::function<void(CLI::App& command, GlobalOptions& options)> setup;
};

const std::vector<CommandEntry>& CommandTable();

// One setup function per command group (each in its own file).
void SetupStudy(CLI::App& command, GlobalOptions& options);
void SetupSample(CLI::App& command, GlobalOptions& options);
void SetupEnqueue(CLI::App& command, GlobalOptions& options);
void SetupWorker(CLI::App& command, GlobalOptions& options);
void SetupStatus(CLI::App& command, GlobalOptions& options);
void SetupQuery(CLI::App& command, GlobalOptions& options);
void SetupExport(CLI::App& command, GlobalOptions& options);
void SetupCancel(CLI::App& command, GlobalOptions& options);
void SetupRetry(CLI::App& command, GlobalOptions& options);
void SetupEval(CLI::App& command, GlobalOptions& options);
void SetupHhc(CLI::App& command, GlobalOptions& options);
void SetupBlade(CLI::App& command, GlobalOptions& options);
void SetupEgo(CLI::App& command, GlobalOptions& options);
void SetupPareto(CLI::App& command, GlobalOptions& options);
void SetupDb(CLI::App& command, GlobalOptions& options);
void SetupSlurm(CLI::App& command, GlobalOptions& options);
void SetupFit(CLI::App& command, GlobalOptions& options);
void SetupFits(CLI::App& command, GlobalOptions& options);
void SetupPredict(CLI::App& command, GlobalOptions& options);
void SetupOptimize(CLI::App& command, GlobalOptions& options);
void SetupGsa(CLI::App& command, GlobalOptions& options);
void SetupVerify(CLI::App& command, GlobalOptions& options);
void SetupActive(CLI::App& command, GlobalOptions& options);
void SetupReport(CLI::App& command, GlobalOptions& options);

}  // namespace rotorstudy::cli
