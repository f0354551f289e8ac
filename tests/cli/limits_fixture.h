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

  // Starts `rotorstudy --db <db> args...` in the background, stdout to /dev/null, stderr to a file.
  pid_t Spawn(const std::vector<std::string>& args, const std::string& stderr_path) {
    std::vector<std::string> argv = {Binary(), "--db", db_};
    argv.insert(argv.end(), args.begin(), args.end());
    const pid_t pid = fork();
    if (pid == 0) {
      FILE* err = std::freopen(stderr_path.c_str(), "w", stderr);
      (void)err;
      FILE* out = std::freopen("/dev/null", "w", stdout);
      (void)out;
      std::vector<char*> raw;
      for (auto& a : argv) raw.push_back(a.data());
      raw.push_back(nullptr);
      execv(raw[0], raw.data());
      _exit(127);
    }
    return pid;
  }
  // The exit code, or 128 + signal; -1 while still running when `block` is false.
  int Wait(pid_t pid, bool block = true) {
    int status = 0;
    const pid_t done = waitpid(pid, &status, block ? 0 : WNOHANG);
    if (done == 0) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  std::string Slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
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
