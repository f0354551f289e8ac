// What a `command` program printed on stdout, turned into an EvaluationResult (docs/spec.md,
// "Command evaluator"). The text is untrusted: the parser checks the limits below before nlohmann
// sees it, never throws, and everything it returns (reason, outputs, detail) is storable: reasons
// are one line of valid UTF-8, outputs finite doubles, detail valid UTF-8 JSON.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/evaluation.h"

namespace rotorstudy::problem {

struct CommandOutputLimits {
  std::size_t max_bytes = 64u << 20;    // the whole of stdout [bytes]
  int max_depth = 64;                   // nesting of arrays and objects, the top object is depth 1
  std::size_t max_reason_bytes = 1000;  // a reason or a quoted excerpt (then cut with "…")
};

// Parses the program's stdout. Ok with every declared output (in `outputs` order) and the
// "detail" value as compact JSON; or failed with a reason that names the program and the rule
// broken (malformed JSON, a limit, invalid UTF-8, a number outside the range of a double, a
// missing or non-finite output), or the program's own {"failed": "..."} reason.
EvaluationResult ParseCommandOutput(std::string_view text, const std::vector<OutputSpec>& outputs,
                                    const std::string& program,
                                    const CommandOutputLimits& limits = {});

// Text that may hold anything (program output, stderr) made fit for a one-line reason: invalid
// UTF-8 becomes U+FFFD, control characters (NUL, newlines, tabs) become spaces, and text longer
// than max_bytes is cut at a character boundary and ends with "…".
std::string OneLineUtf8(std::string_view text, std::size_t max_bytes);

}  // namespace rotorstudy::problem
