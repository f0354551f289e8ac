// The command evaluator and its process runner; see command_evaluator.h.
#include "engine/problem/command/command_evaluator.h"

#include <errno.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>

#include "engine/core/errors.h"
#include "engine/problem/command/command_output.h"

namespace rotorstudy::problem {
namespace {

constexpr std::size_t kStderrTail = 4096;
const CommandOutputLimits kOutputLimits;

std::string Tail(const std::string& text, std::size_t n) {
  std::string t = text.size() > n ? text.substr(text.size() - n) : text;
  // One line for messages: the last non-empty line of stderr.
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) t.pop_back();
  const auto newline = t.find_last_of('\n');
  return newline == std::string::npos ? t : t.substr(newline + 1);
}

void SetNonBlocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK); }

}  // namespace

ProcessOutcome RunProcess(const std::vector<std::string>& argv, const std::string& directory,
                          const std::string& input, double timeout_s,
                          const std::atomic<bool>* cancel, std::size_t max_output_bytes,
                          const std::vector<std::string>* environment) {
  ProcessOutcome outcome;
  int in_pipe[2], out_pipe[2], err_pipe[2], exec_pipe[2];
  if (pipe2(in_pipe, O_CLOEXEC) != 0 || pipe2(out_pipe, O_CLOEXEC) != 0 ||
      pipe2(err_pipe, O_CLOEXEC) != 0 || pipe2(exec_pipe, O_CLOEXEC) != 0) {
    outcome.start_error = fmt::format("pipe: {}", std::strerror(errno));
    return outcome;
  }
  // Everything the child needs is built before fork: after it, only async-signal-safe calls.
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<char*> envp;
  if (environment != nullptr) {
    for (const auto& e : *environment) envp.push_back(const_cast<char*>(e.c_str()));
    envp.push_back(nullptr);
  }
  const pid_t parent = getpid();

  const pid_t pid = fork();
  if (pid < 0) {
    outcome.start_error = fmt::format("fork: {}", std::strerror(errno));
    for (int fd : {in_pipe[0], in_pipe[1], out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1],
                   exec_pipe[0], exec_pipe[1]}) {
      close(fd);
    }
    return outcome;
  }
  if (pid == 0) {
    // Child: dies with the thread that started it (a worker killed with SIGKILL leaves no
    // program behind); the parent may have died before prctl, so check it is still there.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    // Own process group (so a timeout kills everything it started), pipes on 0/1/2.
    setpgid(0, 0);
    signal(SIGPIPE, SIG_DFL);
    signal(SIGXFSZ, SIG_DFL);  // rotorstudy ignores it; the program gets the default back
    dup2(in_pipe[0], 0);
    dup2(out_pipe[1], 1);
    dup2(err_pipe[1], 2);
    if (!directory.empty() && chdir(directory.c_str()) != 0) {
      const int e = errno;
      (void)!write(exec_pipe[1], &e, sizeof(e));
      _exit(127);
    }
    if (environment != nullptr) {
      execvpe(args[0], args.data(), envp.data());
    } else {
      execvp(args[0], args.data());
    }
    const int e = errno;
    (void)!write(exec_pipe[1], &e, sizeof(e));
    _exit(127);
  }
  setpgid(pid, pid);  // also from the parent, to close the race with the child's setpgid
  close(in_pipe[0]);
  close(out_pipe[1]);
  close(err_pipe[1]);
  close(exec_pipe[1]);

  int exec_errno = 0;
  const ssize_t n = read(exec_pipe[0], &exec_errno, sizeof(exec_errno));
  close(exec_pipe[0]);
  if (n == static_cast<ssize_t>(sizeof(exec_errno))) {
    close(in_pipe[1]);
    close(out_pipe[0]);
    close(err_pipe[0]);
    waitpid(pid, nullptr, 0);
    outcome.start_error =
        fmt::format("cannot run '{}' in '{}': {}", argv[0], directory, std::strerror(exec_errno));
    return outcome;
  }
  outcome.started = true;

  SetNonBlocking(in_pipe[1]);
  SetNonBlocking(out_pipe[0]);
  SetNonBlocking(err_pipe[0]);
  int in_fd = in_pipe[1], out_fd = out_pipe[0], err_fd = err_pipe[0];
  std::size_t written = 0;
  if (input.empty()) {
    close(in_fd);
    in_fd = -1;
  }
  char buffer[65536];
  // Reads what is there now from stdout or stderr; false at end of file or on an error (the fd
  // is then closed) or when stdout passed the limit.
  auto read_some = [&](int& fd) {
    const bool is_out = fd == out_fd;
    const ssize_t r = read(fd, buffer, sizeof(buffer));
    if (r > 0) {
      std::string& sink = is_out ? outcome.out : outcome.err;
      sink.append(buffer, static_cast<std::size_t>(r));
      if (is_out && sink.size() > max_output_bytes) {
        sink.resize(max_output_bytes);
        outcome.output_limit = true;
        return false;
      }
      if (!is_out && sink.size() > 4 * kStderrTail) sink.erase(0, sink.size() - kStderrTail);
      return true;
    }
    if (r < 0 && (errno == EAGAIN || errno == EINTR)) return false;
    close(fd);
    fd = -1;
    return false;
  };
  bool reaped = false;
  int status = 0;
  // Readable when the program exits (Linux 5.3+); without it, waitpid below polls.
#ifdef SYS_pidfd_open
  const int pid_fd = static_cast<int>(syscall(SYS_pidfd_open, pid, 0));
#else
  const int pid_fd = -1;
#endif
  const auto start = std::chrono::steady_clock::now();
  while (true) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed >= timeout_s) {
      outcome.timed_out = true;
      break;
    }
    if (cancel != nullptr && cancel->load()) {
      outcome.cancelled = true;
      break;
    }
    struct pollfd fds[4];
    int count = 0;
    if (in_fd >= 0) fds[count++] = {in_fd, POLLOUT, 0};
    if (out_fd >= 0) fds[count++] = {out_fd, POLLIN, 0};
    if (err_fd >= 0) fds[count++] = {err_fd, POLLIN, 0};
    if (pid_fd >= 0) fds[count++] = {pid_fd, POLLIN, 0};
    const double longest_ms = (pid_fd < 0 && out_fd < 0 && err_fd < 0) ? 10.0 : 100.0;
    const int wait_ms = static_cast<int>(std::min(longest_ms, 1000.0 * (timeout_s - elapsed)) + 1);
    if (poll(fds, static_cast<nfds_t>(count), wait_ms) < 0 && errno != EINTR) break;
    for (int i = 0; i < count; ++i) {
      if (fds[i].revents == 0 || fds[i].fd == pid_fd) continue;
      if (fds[i].fd == in_fd) {
        const ssize_t w = write(in_fd, input.data() + written, input.size() - written);
        if (w > 0) written += static_cast<std::size_t>(w);
        if (w < 0 && errno != EAGAIN) written = input.size();  // the program closed stdin
        if (written >= input.size()) {
          close(in_fd);
          in_fd = -1;
        }
      } else {
        read_some(fds[i].fd == out_fd ? out_fd : err_fd);
      }
    }
    if (outcome.output_limit) break;
    // The program itself has exited: what it wrote is in the pipes now. Read that without
    // waiting for a child it left behind (which may hold stdout open for ever) to close them.
    // The pipes hold at most a pipe buffer of the program's own output, so the drain is bounded
    // also when a leftover child keeps writing.
    if (waitpid(pid, &status, WNOHANG) == pid) {
      reaped = true;
      for (int* fd : {&out_fd, &err_fd}) {
        for (std::size_t drained = 0; *fd >= 0 && drained < (8u << 20) && read_some(*fd);) {
          drained += sizeof(buffer);
        }
      }
      break;
    }
  }
  if (pid_fd >= 0) close(pid_fd);
  if (in_fd >= 0) close(in_fd);
  if (out_fd >= 0) close(out_fd);
  if (err_fd >= 0) close(err_fd);
  if (outcome.timed_out || outcome.cancelled || outcome.output_limit) kill(-pid, SIGKILL);

  while (!reaped && waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) outcome.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) outcome.signal = WTERMSIG(status);
  // Anything the program left running in its group goes with it.
  kill(-pid, SIGKILL);
  return outcome;
}

CommandEvaluator::CommandEvaluator(const CommandSpec& command, DesignSpace space,
                                   std::vector<OutputSpec> outputs)
    : command_(command), space_(std::move(space)), outputs_(std::move(outputs)) {
  if (command_.argv.empty()) throw SpecError("command evaluator needs a program (problem.argv)");
}

std::string CommandEvaluator::Identity() const {
  // Everything that decides what the program is given and what is required of it (docs/spec.md,
  // "Evaluator identity"); the condition and the fidelity are part of the point identity.
  const auto text = [](const nlohmann::json& j) {
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  };
  std::vector<std::string> variables, outputs;
  for (const auto& v : space_.variables()) variables.push_back(v.name);
  for (const auto& o : outputs_) outputs.push_back(o.name);
  std::vector<std::string> env = command_.env;
  std::sort(env.begin(), env.end());
  env.erase(std::unique(env.begin(), env.end()), env.end());
  return fmt::format("command:v2;argv={};version={};cwd={};variables={};outputs={};env={}",
                     text(command_.argv), text(command_.version), text(command_.working_directory),
                     text(variables), text(outputs), text(env));
}

EvaluationResult CommandEvaluator::Evaluate(const DesignVector& x, const Condition& condition,
                                            const Fidelity& fidelity) {
  nlohmann::json input;
  nlohmann::json variables = nlohmann::json::object();
  for (std::size_t i = 0; i < x.size(); ++i) variables[space_.variables()[i].name] = x[i];
  input["variables"] = variables;
  input["x"] = x.values();
  input["condition"] = {{"name", condition.name}, {"parameters", condition.parameters}};
  input["fidelity"] = fidelity.level;

  // The program's whole environment: the allow-listed variables the worker has, its values.
  std::vector<std::string> environment;
  for (const auto& name : command_.env) {
    if (const char* value = std::getenv(name.c_str())) environment.push_back(name + "=" + value);
  }
  const ProcessOutcome run =
      RunProcess(command_.argv, command_.working_directory,
                 input.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n",
                 command_.timeout_s, cancel_, kOutputLimits.max_bytes, &environment);
  const std::string program = OneLineUtf8(command_.argv[0], 200);
  const std::string stderr_tail = OneLineUtf8(Tail(run.err, kStderrTail), 500);
  const std::string with_stderr =
      stderr_tail.empty() ? "" : fmt::format("; stderr: {}", stderr_tail);
  if (!run.started) return EvaluationResult::Failed(OneLineUtf8(run.start_error, 1000));
  if (run.cancelled) return EvaluationResult::Failed("cancelled");
  if (run.timed_out) {
    return EvaluationResult::Failed(fmt::format("'{}' timed out after {} s and was killed{}",
                                                program, command_.timeout_s, with_stderr));
  }
  if (run.output_limit) {
    return EvaluationResult::Failed(
        fmt::format("'{}' printed more than {} MiB on stdout (the output limit) and was killed",
                    program, kOutputLimits.max_bytes >> 20));
  }
  if (run.signal != 0) {
    return EvaluationResult::Failed(fmt::format("'{}' was killed by signal {} ({}){}", program,
                                                run.signal, strsignal(run.signal), with_stderr));
  }
  if (run.exit_code != 0) {
    return EvaluationResult::Failed(
        fmt::format("'{}' exited with status {}{}", program, run.exit_code, with_stderr));
  }
  return ParseCommandOutput(run.out, outputs_, program, kOutputLimits);
}

}  // namespace rotorstudy::problem
