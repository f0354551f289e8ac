// Running the real binary under resource limits (prlimit) or in the background, for the CLI tests
// of queries, exports, backups and full disks.
#pragma once

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/cli/cli_fixture.h"

namespace rotorstudy::testing {

class LimitsCli : public CliTest {
 protected:
  // `prlimit <limits> -- rotorstudy --db <db> args...` (through sh so that stdout can go to a
  // file rather than into this process's memory). `limits` such as {"--fsize=65536"}.
  RunResult RsLimited(const std::vector<std::string>& limits, std::vector<std::string> args,
                      const std::string& stdout_path = "") {
    std::string script = "exec";
    if (!limits.empty()) {
      script += " prlimit";
      for (const auto& l : limits) script += " " + l;
      script += " --";
    }
    script += " \"$@\"";
    if (!stdout_path.empty()) script += " >'" + stdout_path + "'";
    std::vector<std::string> argv = {"/bin/sh", "-c", script, "sh", Binary(), "--db", db_};
    argv.insert(argv.end(), args.begin(), args.end());
    const problem::ProcessOutcome p =
        problem::RunProcess(argv, dir_.path(), "", 600.0, nullptr, 64u << 20);
    RunResult r;
    r.exit_code = p.signal ? 128 + p.signal : p.exit_code;
    r.out = p.out;
    r.err = p.err;
    return r;
  }

  // Names of the files in the scratch directory whose name contains `part`.
  std::vector<std::string> FilesContaining(const std::string& part) {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir_.path())) {
      const std::string name = entry.path().filename().string();
      if (name.find(part) != std::string::npos) names.push_back(name);
    }
    return names;
  }
};

}  // namespace rotorstudy::testing
