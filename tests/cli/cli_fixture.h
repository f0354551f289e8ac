// Running the real binary on a scratch database, for the CLI tests.
#pragma once

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "tests/support/test_support.h"

namespace rotorstudy::testing {

class CliTest : public ::testing::Test {
 protected:
  CliTest() : dir_("cli"), db_(dir_.File("study.db")) {}

  // rotorstudy --db <scratch> args...
  RunResult Rs(std::vector<std::string> args, const std::map<std::string, std::string>& env = {}) {
    args.insert(args.begin(), {"--db", db_});
    return RunBinary(args, env, dir_.path());
  }
  std::string WriteFile(const std::string& name, const std::string& text) {
    const std::string path = dir_.File(name);
    std::ofstream(path) << text;
    return path;
  }
  std::string Example(const std::string& name) {
    return SourceDir() + "/examples/benchmarks/" + name;
  }
  void MustSucceed(const RunResult& r) {
    ASSERT_EQ(r.exit_code, 0) << "stdout: " << r.out << "\nstderr: " << r.err;
  }
  // Starts `rotorstudy --db <scratch> args...` in the background, stdout to /dev/null, stderr to
  // `stderr_path`.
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

  ScratchDir dir_;
  std::string db_;
};

}  // namespace rotorstudy::testing
