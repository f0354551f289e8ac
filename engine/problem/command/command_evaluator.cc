// The command evaluator and its process runner; see command_evaluator.h.
#include "engine/problem/command/command_evaluator.h"

#include <errno.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "engine/core/errors.h"

namespace rotorstudy::problem {
namespace {

constexpr std::size_t kStderrTail = 4096;
constexpr std::size_t kMaxOutputBytes = 64u << 20;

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
                          const std::atomic<bool>* cancel, std::size_t max_output_bytes) {
  ProcessOutcome outcome;
  int in_pipe[2], out_pipe[2], err_pipe[2], exec_pipe[2];
  if (pipe2(in_pipe, O_CLOEXEC) != 0 || pipe2(out_pipe, O_CLOEXEC) != 0 ||
      pipe2(err_pipe, O_CLOEXEC) != 0 || pipe2(exec_pipe, O_CLOEXEC) != 0) {
    outcome.start_error = fmt::format("pipe: {}", std::strerror(errno));
    return outcome;
  }
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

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
    // Child: own process group (so a timeout kills everything it started), pipes on 0/1/2.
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
    execvp(args[0], args.data());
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
  const auto start = std::chrono::steady_clock::now();
  char buffer[65536];
  while (out_fd >= 0 || err_fd >= 0) {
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
    struct pollfd fds[3];
    int count = 0;
    if (in_fd >= 0) fds[count++] = {in_fd, POLLOUT, 0};
    if (out_fd >= 0) fds[count++] = {out_fd, POLLIN, 0};
    if (err_fd >= 0) fds[count++] = {err_fd, POLLIN, 0};
    const int wait_ms = static_cast<int>(std::min(100.0, 1000.0 * (timeout_s - elapsed)) + 1);
    if (poll(fds, static_cast<nfds_t>(count), wait_ms) < 0 && errno != EINTR) break;
    for (int i = 0; i < count; ++i) {
      if (fds[i].revents == 0) continue;
      if (fds[i].fd == in_fd) {
        const ssize_t w = write(in_fd, input.data() + written, input.size() - written);
        if (w > 0) written += static_cast<std::size_t>(w);
        if (w < 0 && errno != EAGAIN) written = input.size();  // the program closed stdin
        if (written >= input.size()) {
          close(in_fd);
          in_fd = -1;
        }
      } else {
        const bool is_out = fds[i].fd == out_fd;
        const ssize_t r = read(fds[i].fd, buffer, sizeof(buffer));
        if (r > 0) {
          std::string& sink = is_out ? outcome.out : outcome.err;
          if (!is_out || sink.size() < max_output_bytes)
            sink.append(buffer, static_cast<std::size_t>(r));
          if (!is_out && sink.size() > 4 * kStderrTail) sink.erase(0, sink.size() - kStderrTail);
        } else if (r == 0 || (errno != EAGAIN && errno != EINTR)) {
          close(fds[i].fd);
          (is_out ? out_fd : err_fd) = -1;
        }
      }
    }
  }
  if (in_fd >= 0) close(in_fd);
  if (out_fd >= 0) close(out_fd);
  if (err_fd >= 0) close(err_fd);
  if (outcome.timed_out || outcome.cancelled) kill(-pid, SIGKILL);

  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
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
  nlohmann::json argv = command_.argv;
  return fmt::format("command:v1;argv={};version={};cwd={}", argv.dump(), command_.version,
                     command_.working_directory);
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

  const ProcessOutcome run =
      RunProcess(command_.argv, command_.working_directory, input.dump() + "\n", command_.timeout_s,
                 cancel_, kMaxOutputBytes);
  const std::string program = command_.argv[0];
  const std::string stderr_tail = Tail(run.err, kStderrTail);
  const std::string with_stderr =
      stderr_tail.empty() ? "" : fmt::format("; stderr: {}", stderr_tail);
  if (!run.started) return EvaluationResult::Failed(run.start_error);
  if (run.cancelled) return EvaluationResult::Failed("cancelled");
  if (run.timed_out) {
    return EvaluationResult::Failed(fmt::format("'{}' timed out after {} s and was killed{}",
                                                program, command_.timeout_s, with_stderr));
  }
  if (run.signal != 0) {
    return EvaluationResult::Failed(fmt::format("'{}' was killed by signal {} ({}){}", program,
                                                run.signal, strsignal(run.signal), with_stderr));
  }
  if (run.exit_code != 0) {
    return EvaluationResult::Failed(
        fmt::format("'{}' exited with status {}{}", program, run.exit_code, with_stderr));
  }
  nlohmann::json output;
  try {
    output = nlohmann::json::parse(run.out);
  } catch (const nlohmann::json::parse_error&) {
    if (run.out.find("NaN") != std::string::npos || run.out.find("Infinity") != std::string::npos) {
      return EvaluationResult::Failed(fmt::format(
          "'{}' printed a non-finite value (NaN or Infinity) where outputs must be finite numbers",
          program));
    }
    std::string shown = run.out.substr(0, 60);
    for (char& c : shown) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    return EvaluationResult::Failed(fmt::format(
        "'{}' printed malformed output (expected one JSON object): \"{}\"", program, shown));
  }
  if (!output.is_object()) {
    return EvaluationResult::Failed(fmt::format("'{}' printed JSON that is not an object: {}",
                                                program, output.dump().substr(0, 60)));
  }
  if (output.contains("failed")) {
    const auto& reason = output["failed"];
    return EvaluationResult::Failed(reason.is_string() ? reason.get<std::string>() : reason.dump());
  }
  std::vector<std::pair<std::string, double>> values;
  for (const auto& spec : outputs_) {
    if (!output.contains(spec.name)) {
      return EvaluationResult::Failed(
          fmt::format("'{}' did not report output '{}'", program, spec.name));
    }
    const auto& value = output[spec.name];
    if (!value.is_number()) {
      return EvaluationResult::Failed(
          fmt::format("output '{}' = {} is not a finite number", spec.name, value.dump()));
    }
    const double v = value.get<double>();
    if (!std::isfinite(v)) {
      return EvaluationResult::Failed(fmt::format("output '{}' = {} is not finite", spec.name, v));
    }
    values.emplace_back(spec.name, v);
  }
  EvaluationResult result = EvaluationResult::Ok(std::move(values));
  if (output.contains("detail")) result.detail_json = output["detail"].dump();
  return result;
}

}  // namespace rotorstudy::problem
