// rotorstudy: the command-line entry point. Builds the commands from the table, parses, runs,
// and turns every error into one line on stderr with exit code 1 (2 for usage errors).
#include <fmt/format.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <typeinfo>

#include "cli/command_table.h"
#include "engine/core/errors.h"
#include "engine/core/text.h"
#include "engine/core/version.h"

namespace {

// A first argument that is not an option and not a command gets a suggestion.
int CheckCommandName(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--db") {
      ++i;
      continue;
    }
    if (!arg.empty() && arg[0] == '-') continue;
    std::vector<std::string> names;
    for (const auto& entry : rotorstudy::cli::CommandTable()) {
      if (arg == entry.name) return 0;
      names.push_back(entry.name);
    }
    const std::string suggestion = rotorstudy::ClosestMatch(arg, names);
    if (suggestion.empty()) {
      std::fprintf(stderr, "rotorstudy: unknown command '%s' (see rotorstudy --help)\n",
                   arg.c_str());
    } else {
      std::fprintf(stderr, "rotorstudy: unknown command '%s'; did you mean '%s'?\n", arg.c_str(),
                   suggestion.c_str());
    }
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  signal(SIGPIPE, SIG_IGN);
  // Past RLIMIT_FSIZE a write then fails with EFBIG, which SQLite and the exports report as one
  // line naming the file ("the file size limit was reached"), instead of the kernel's SIGXFSZ
  // ending the process mid-write without a word. Programs we start get the default back.
  signal(SIGXFSZ, SIG_IGN);
  using rotorstudy::cli::GlobalOptions;
  GlobalOptions options;
  CLI::App app{
      "rotorstudy: surrogate-based design optimization of helicopter rotor blades, with "
      "every evaluation recorded in SQLite"};
  app.name("rotorstudy");
  app.fallthrough();
  app.require_subcommand(1);
  app.set_version_flag("--version", fmt::format("rotorstudy {} ({})", rotorstudy::EngineVersion(),
                                                rotorstudy::BuildId()));
  CLI::Option* db_option =
      app.add_option("--db", options.db_path,
                     "SQLite database file, or a PostgreSQL URI (postgresql://...)")
          ->envname("ROTORSTUDY_DB")
          ->capture_default_str();
  // An empty path would be SQLite's throw-away temporary database, and CLI11 ignores an empty
  // ROTORSTUDY_DB (falling back to the default file): both are refused before any command runs.
  app.parse_complete_callback([db_option, &options] {
    const char* env = std::getenv("ROTORSTUDY_DB");
    if (db_option->count() == 0 && env != nullptr && *env == '\0') {
      throw rotorstudy::UsageError(
          "ROTORSTUDY_DB is set but empty; unset it or set it to a database file");
    }
    if (options.db_path.empty()) {
      throw rotorstudy::UsageError("--db \"\": the database path is empty");
    }
  });
  app.add_flag("--quiet,-q", options.quiet, "no progress on stderr");
  app.add_flag("--debug", options.debug, "print errors with their full context");
  for (const auto& entry : rotorstudy::cli::CommandTable()) {
    CLI::App* command = app.add_subcommand(entry.name, entry.summary);
    command->fallthrough();
    entry.setup(*command, options);
  }
  if (const int code = CheckCommandName(argc, argv); code != 0) return code;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "rotorstudy: usage: %s (see --help)\n", e.what());
    return 2;
  } catch (const rotorstudy::UsageError& e) {
    std::fprintf(stderr, "rotorstudy: usage: %s\n", e.what());
    return 2;
  } catch (const rotorstudy::Error& e) {
    if (options.debug) {
      std::fprintf(stderr, "rotorstudy: error (%s): %s\n", typeid(e).name(), e.what());
    } else {
      std::fprintf(stderr, "rotorstudy: error: %s\n", e.what());
    }
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rotorstudy: internal error: %s\n", e.what());
    return 1;
  }
  return options.exit_code;
}
