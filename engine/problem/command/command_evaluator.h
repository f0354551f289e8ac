// The `command` evaluator: runs the user's program for each design (argv without a shell),
// writes the design as JSON on its stdin and reads the outputs as JSON from its stdout.
// Protocol (docs/spec.md):
//   stdin : {"variables": {"x1": 0.5, ...}, "x": [0.5, ...], "condition": {"name": "...",
//            "parameters": {...}}, "fidelity": "default"}
//   stdout: {"y": 1.25, "g": -0.1}            every declared output, finite numbers
//           or {"failed": "reason"}           an expected failure of the user's model
//           an optional "detail": {...} is stored as the result's JSON detail.
// A timeout, a non-zero exit, a signal, missing, non-finite or malformed output, or output beyond
// the limits of command_output.h all give a failed result with the reason (and the tail of
// stderr); never an exception. The program's environment is CommandSpec::env only.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "engine/core/evaluator.h"
#include "engine/problem/spec/study_spec.h"

namespace rotorstudy::problem {

class CommandEvaluator : public Evaluator {
 public:
  CommandEvaluator(const CommandSpec& command, DesignSpace space, std::vector<OutputSpec> outputs);

  std::string Identity() const override;
  const DesignSpace& Space() const override { return space_; }
  std::vector<OutputSpec> Outputs() const override { return outputs_; }
  EvaluationResult Evaluate(const DesignVector& x, const Condition& condition,
                            const Fidelity& fidelity) override;
  void SetCancelFlag(const std::atomic<bool>* cancel) override { cancel_ = cancel; }

 private:
  CommandSpec command_;
  DesignSpace space_;
  std::vector<OutputSpec> outputs_;
  const std::atomic<bool>* cancel_ = nullptr;
};

// What running a program produced.
struct ProcessOutcome {
  bool started = false;
  bool timed_out = false;
  bool cancelled = false;
  bool output_limit = false;  // stdout reached max_output_bytes: the program was killed
  int exit_code = -1;         // valid when the program exited
  int signal = 0;             // the signal that ended it, 0 if none
  std::string out;            // stdout (at most max_output_bytes)
  std::string err;            // stderr (its last 4 KiB)
  std::string start_error;
};

// Runs argv in `directory` with `input` on stdin and returns when the program itself has exited
// (what it wrote is read to the end; a child it left behind holding stdout open does not keep
// this waiting), at `timeout_s`, when *cancel becomes true, or when stdout exceeds
// `max_output_bytes`; then kills the program's whole process group. The program gets
// PR_SET_PDEATHSIG = SIGKILL: if the calling thread dies (the worker is killed), so does the
// program. `environment` ("NAME=value" entries) is the program's whole environment; nullptr
// passes the caller's. argv[0] is looked up in the caller's PATH.
ProcessOutcome RunProcess(const std::vector<std::string>& argv, const std::string& directory,
                          const std::string& input, double timeout_s,
                          const std::atomic<bool>* cancel, std::size_t max_output_bytes,
                          const std::vector<std::string>* environment = nullptr);

}  // namespace rotorstudy::problem
