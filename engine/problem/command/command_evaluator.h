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
// stderr); never an exception.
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
  int exit_code = -1;  // valid when the program exited
  int signal = 0;      // the signal that ended it, 0 if none
  std::string out;     // stdout (truncated at the limit)
  std::string err;     // stderr (its last 4 KiB)
  std::string start_error;
};

// Runs argv in `directory` with `input` on stdin; kills the whole process group at `timeout_s`
// or when *cancel becomes true. stdout beyond `max_output_bytes` is dropped.
ProcessOutcome RunProcess(const std::vector<std::string>& argv, const std::string& directory,
                          const std::string& input, double timeout_s,
                          const std::atomic<bool>* cancel, std::size_t max_output_bytes);

}  // namespace rotorstudy::problem
