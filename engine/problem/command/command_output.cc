// Parsing a command program's stdout with limits; see command_output.h.
#include "engine/problem/command/command_output.h"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

namespace rotorstudy::problem {
namespace {

constexpr std::size_t kExcerptBytes = 60;
constexpr const char* kReplacement = "\xEF\xBF\xBD";  // U+FFFD
constexpr const char* kEllipsis = "\xE2\x80\xA6";     // U+2026

// Length of the well-formed UTF-8 sequence at s[i] (RFC 3629: no overlong forms, no surrogates,
// nothing above U+10FFFF), or 0 when the bytes there are not one.
std::size_t Utf8SequenceLength(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c == 0xE0) {
    n = 3;
    lo = 0xA0;
  } else if ((c >= 0xE1 && c <= 0xEC) || c == 0xEE || c == 0xEF) {
    n = 3;
  } else if (c == 0xED) {
    n = 3;
    hi = 0x9F;
  } else if (c == 0xF0) {
    n = 4;
    lo = 0x90;
  } else if (c >= 0xF1 && c <= 0xF3) {
    n = 4;
  } else if (c == 0xF4) {
    n = 4;
    hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > s.size() || byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return n;
}

// Offset of the first byte that does not start a well-formed UTF-8 sequence, if any.
std::optional<std::size_t> FirstInvalidUtf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = Utf8SequenceLength(s, i);
    if (n == 0) return i;
    i += n;
  }
  return std::nullopt;
}

// Deepest nesting of arrays and objects outside strings, scanning at most until `limit` is
// exceeded. On valid JSON this is the nesting nlohmann will build; on invalid JSON nlohmann stops
// at the first error, before any deeper nesting than this scan has seen.
int NestingDepth(std::string_view s, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : s) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > deepest) deepest = depth;
      if (deepest > limit) return deepest;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

std::string Excerpt(std::string_view text) {
  return OneLineUtf8(text.substr(0, 4 * kExcerptBytes), kExcerptBytes);
}

std::string Dump(const nlohmann::json& value) {
  return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string SizeText(std::size_t bytes) {
  if (bytes >= (1u << 20) && bytes % (1u << 20) == 0) return fmt::format("{} MiB", bytes >> 20);
  return fmt::format("{} bytes", bytes);
}

EvaluationResult Parse(std::string_view text, const std::vector<OutputSpec>& outputs,
                       const std::string& program, const CommandOutputLimits& limits) {
  if (text.size() > limits.max_bytes) {
    return EvaluationResult::Failed(
        fmt::format("'{}' printed more than {} on stdout (the output limit)", program,
                    SizeText(limits.max_bytes)));
  }
  if (const auto bad = FirstInvalidUtf8(text)) {
    return EvaluationResult::Failed(fmt::format(
        "'{}' printed bytes that are not UTF-8 (at byte {}; JSON must be UTF-8): \"{}\"", program,
        *bad, Excerpt(text)));
  }
  // nlohmann stops reading at a NUL byte, so '{"y": 1}\0anything' would pass; JSON has none.
  if (const auto nul = text.find('\0'); nul != std::string_view::npos) {
    return EvaluationResult::Failed(
        fmt::format("'{}' printed a NUL byte (at byte {}; JSON text has none): \"{}\"", program,
                    nul, Excerpt(text)));
  }
  if (NestingDepth(text, limits.max_depth) > limits.max_depth) {
    return EvaluationResult::Failed(
        fmt::format("'{}' printed JSON nested deeper than {} levels (the nesting limit)", program,
                    limits.max_depth));
  }
  nlohmann::json output;
  try {
    output = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    if (text.find("NaN") != std::string_view::npos ||
        text.find("Infinity") != std::string_view::npos) {
      return EvaluationResult::Failed(fmt::format(
          "'{}' printed a non-finite value (NaN or Infinity) where outputs must be finite numbers",
          program));
    }
    return EvaluationResult::Failed(
        fmt::format("'{}' printed malformed output (expected one JSON object; error at byte {}): "
                    "\"{}\"",
                    program, e.byte, Excerpt(text)));
  } catch (const nlohmann::json::out_of_range& e) {
    // nlohmann reports "number overflow parsing '<token>'" (error 406).
    const std::string what = e.what();
    const auto open = what.find("parsing '");
    const std::string token =
        open == std::string::npos ? "" : what.substr(open + 9, what.rfind('\'') - open - 9);
    return EvaluationResult::Failed(
        fmt::format("'{}' printed a number outside the range of a double (|x| <= 1.8e308): {}",
                    program, OneLineUtf8(token, kExcerptBytes)));
  } catch (const nlohmann::json::exception& e) {
    return EvaluationResult::Failed(fmt::format("'{}' printed JSON that cannot be read: {}",
                                                program, OneLineUtf8(e.what(), kExcerptBytes * 2)));
  }
  if (!output.is_object()) {
    return EvaluationResult::Failed(
        fmt::format("'{}' printed JSON that is not an object: {}", program, Excerpt(text)));
  }
  if (const auto failed = output.find("failed"); failed != output.end()) {
    std::string reason = OneLineUtf8(
        failed->is_string() ? failed->get<std::string>() : Dump(*failed), limits.max_reason_bytes);
    if (reason.find_first_not_of(' ') == std::string::npos) {
      reason = fmt::format("'{}' reported a failure without a reason", program);
    }
    return EvaluationResult::Failed(std::move(reason));
  }
  std::vector<std::pair<std::string, double>> values;
  for (const auto& spec : outputs) {
    const auto value = output.find(spec.name);
    if (value == output.end()) {
      return EvaluationResult::Failed(
          fmt::format("'{}' did not report output '{}'", program, spec.name));
    }
    if (!value->is_number()) {
      return EvaluationResult::Failed(fmt::format("output '{}' = {} is not a finite number",
                                                  spec.name,
                                                  OneLineUtf8(Dump(*value), kExcerptBytes)));
    }
    const double v = value->get<double>();
    if (!std::isfinite(v)) {
      return EvaluationResult::Failed(fmt::format("output '{}' = {} is not finite", spec.name, v));
    }
    values.emplace_back(spec.name, v);
  }
  EvaluationResult result = EvaluationResult::Ok(std::move(values));
  if (const auto detail = output.find("detail"); detail != output.end()) {
    result.detail_json = Dump(*detail);
  }
  return result;
}

}  // namespace

std::string OneLineUtf8(std::string_view text, std::size_t max_bytes) {
  std::string out;
  bool cut = false;
  for (std::size_t i = 0; i < text.size();) {
    if (out.size() > max_bytes) {
      cut = true;
      break;
    }
    const std::size_t n = Utf8SequenceLength(text, i);
    if (n == 0) {
      out += kReplacement;
      ++i;
    } else if (n == 1) {
      const unsigned char c = static_cast<unsigned char>(text[i]);
      out += (c < 0x20 || c == 0x7F) ? ' ' : static_cast<char>(c);
      ++i;
    } else {
      out.append(text.data() + i, n);
      i += n;
    }
  }
  if (!cut && out.size() <= max_bytes) return out;
  // Cut at a character boundary so that the text and the ellipsis fit in max_bytes.
  std::size_t keep = max_bytes >= 3 ? max_bytes - 3 : 0;
  while (keep > 0 && (static_cast<unsigned char>(out[keep]) & 0xC0) == 0x80) --keep;
  out.resize(keep);
  return out + kEllipsis;
}

EvaluationResult ParseCommandOutput(std::string_view text, const std::vector<OutputSpec>& outputs,
                                    const std::string& program, const CommandOutputLimits& limits) {
  try {
    EvaluationResult result = Parse(text, outputs, program, limits);
    // The program's name comes from the spec; keep the whole reason one line all the same.
    if (!result.ok()) result.reason = OneLineUtf8(result.reason, 4 * limits.max_reason_bytes);
    return result;
  } catch (const std::exception& e) {
    // Not expected (allocation failure, a library exception not handled above); still an
    // outcome, not a crash of the worker.
    return EvaluationResult::Failed(fmt::format("could not read the output of '{}': {}", program,
                                                OneLineUtf8(e.what(), kExcerptBytes * 2)));
  }
}

}  // namespace rotorstudy::problem
