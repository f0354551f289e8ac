// ParseCommandOutput on random and adversarial program output: it never throws, and it returns
// either ok with every declared output finite, or failed with a one-line UTF-8 reason; whatever
// it returns can be dumped as JSON (what the store and `--json` output do with it).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/core/seed.h"
#include "engine/problem/command/command_output.h"

namespace rotorstudy::problem {
namespace {

const std::vector<OutputSpec> kOutputs = {{"y", "-", ""}, {"g", "-", ""}};

// Strict nlohmann dump: throws on invalid UTF-8.
bool DumpsStrictly(const std::string& text) {
  try {
    (void)nlohmann::json(text).dump();
    return true;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

// The contract, for any input. Returns the result for case-specific checks.
EvaluationResult CheckContract(const std::string& text,
                               const CommandOutputLimits& limits = CommandOutputLimits{}) {
  EvaluationResult result;
  EXPECT_NO_THROW(result = ParseCommandOutput(text, kOutputs, "model", limits))
      << "input of " << text.size() << " bytes";
  if (result.ok()) {
    EXPECT_TRUE(result.reason.empty());
    EXPECT_EQ(result.outputs.size(), kOutputs.size());
    for (std::size_t i = 0; i < result.outputs.size() && i < kOutputs.size(); ++i) {
      EXPECT_EQ(result.outputs[i].first, kOutputs[i].name);
      EXPECT_TRUE(std::isfinite(result.outputs[i].second));
    }
    if (!result.detail_json.empty()) {
      EXPECT_TRUE(DumpsStrictly(result.detail_json));
      EXPECT_NO_THROW((void)nlohmann::json::parse(result.detail_json).dump());
    }
  } else {
    EXPECT_FALSE(result.reason.empty());
    EXPECT_TRUE(result.outputs.empty());
    EXPECT_TRUE(DumpsStrictly(result.reason)) << "reason is not UTF-8";
    for (const char c : result.reason) {
      EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20) << "control character in the reason";
    }
    EXPECT_LE(result.reason.size(), 4 * limits.max_reason_bytes + 3);
  }
  return result;
}

std::string RandomBytes(Rng& rng, std::size_t max_length) {
  std::string s(rng.UniformInt(max_length + 1), '\0');
  for (char& c : s) c = static_cast<char>(rng.UniformInt(256));
  return s;
}

// Pieces that JSON and its failure modes are made of.
const std::vector<std::string> kTokens = {
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "\"y\"",
    "\"g\"",
    "\"detail\"",
    "\"failed\"",
    "1",
    "-0.5",
    "1e308",
    "1e999",
    "-1e999",
    "1e-999",
    "NaN",
    "Infinity",
    "null",
    "true",
    "\\",
    "\\u0000",
    "\\ud800",
    "\\udc00",
    "\\u00e9",
    " ",
    "\n",
    std::string(1, '\0'),
    "\xff",
    "\xc3\xa9",
    "\xc0\xaf",
    "\xed\xa0\x80",
    "\xf4\x90\x80\x80",
    "\xe2\x82",
    "18446744073709551616",
    "123456789012345678901234567890e300",
    "\"abc",
};

std::string TokenSoup(Rng& rng) {
  std::string s;
  const std::size_t n = rng.UniformInt(40);
  for (std::size_t i = 0; i < n; ++i) s += kTokens[rng.UniformInt(kTokens.size())];
  return s;
}

std::string RandomString(Rng& rng) {
  static const std::vector<std::string> kPieces = {
      "a", "y", "é", "\\n", "\\\"", "\\u0000", "\\ud83d\\ude00", "\\\\", "日本", " "};
  std::string s = "\"";
  const std::size_t n = rng.UniformInt(6);
  for (std::size_t i = 0; i < n; ++i) s += kPieces[rng.UniformInt(kPieces.size())];
  return s + "\"";
}

std::string RandomNumber(Rng& rng) {
  static const std::vector<std::string> kNumbers = {"0",
                                                    "-0",
                                                    "1",
                                                    "2.5",
                                                    "-1e-320",
                                                    "1.7976931348623157e308",
                                                    "1.8e308",
                                                    "4e-324",
                                                    "9223372036854775807",
                                                    "-9223372036854775809",
                                                    "18446744073709551615",
                                                    "1e999"};
  return kNumbers[rng.UniformInt(kNumbers.size())];
}

std::string RandomValue(Rng& rng, int depth) {
  const std::uint64_t kind = depth > 6 ? rng.UniformInt(3) : rng.UniformInt(6);
  switch (kind) {
    case 0:
      return RandomNumber(rng);
    case 1:
      return RandomString(rng);
    case 2:
      return rng.UniformInt(2) ? "null" : "false";
    case 3: {
      std::string s = "[";
      const std::size_t n = rng.UniformInt(4);
      for (std::size_t i = 0; i < n; ++i) s += (i ? "," : "") + RandomValue(rng, depth + 1);
      return s + "]";
    }
    default: {
      std::string s = "{";
      const std::size_t n = rng.UniformInt(4);
      for (std::size_t i = 0; i < n; ++i) {
        s += (i ? "," : "") + RandomString(rng) + ":" + RandomValue(rng, depth + 1);
      }
      return s + "}";
    }
  }
}

// A plausible program output: the outputs (sometimes missing, repeated or not numbers), maybe a
// detail or a failed reason, then possibly damaged.
std::string RandomOutput(Rng& rng) {
  std::string s = "{";
  std::vector<std::string> members;
  for (const char* name : {"y", "g"}) {
    const std::uint64_t how = rng.UniformInt(8);
    if (how == 0) continue;
    members.push_back(std::string("\"") + name +
                      "\":" + (how < 5 ? RandomNumber(rng) : RandomValue(rng, 1)));
    if (how == 7) members.push_back(std::string("\"") + name + "\":" + RandomNumber(rng));
  }
  if (rng.UniformInt(2)) members.push_back("\"detail\":" + RandomValue(rng, 1));
  if (rng.UniformInt(6) == 0) members.push_back("\"failed\":" + RandomValue(rng, 1));
  for (std::size_t i = 0; i < members.size(); ++i) s += (i ? "," : "") + members[i];
  s += "}\n";
  switch (rng.UniformInt(6)) {
    case 0:  // truncated
      s.resize(rng.UniformInt(s.size() + 1));
      break;
    case 1:  // one byte replaced by anything
      if (!s.empty()) s[rng.UniformInt(s.size())] = static_cast<char>(rng.UniformInt(256));
      break;
    case 2:  // one byte inserted
      s.insert(rng.UniformInt(s.size() + 1), 1, static_cast<char>(rng.UniformInt(256)));
      break;
    default:
      break;
  }
  return s;
}

TEST(CommandOutputFuzz, RandomBytesNeverThrow) {
  Rng rng(DeriveSeed(20261217, "command-output-fuzz", 0));
  for (int i = 0; i < 10000; ++i) CheckContract(RandomBytes(rng, 64));
}

TEST(CommandOutputFuzz, TokenSoupNeverThrows) {
  Rng rng(DeriveSeed(20261217, "command-output-fuzz", 1));
  for (int i = 0; i < 20000; ++i) CheckContract(TokenSoup(rng));
}

TEST(CommandOutputFuzz, DamagedProgramOutputsNeverThrow) {
  Rng rng(DeriveSeed(20261217, "command-output-fuzz", 2));
  int ok = 0, failed = 0;
  for (int i = 0; i < 20000; ++i) (CheckContract(RandomOutput(rng)).ok() ? ok : failed)++;
  // Both outcomes are exercised.
  EXPECT_GT(ok, 100);
  EXPECT_GT(failed, 100);
}

TEST(CommandOutput, DeepNestingFailsOnTheLimitWithoutRecursing) {
  for (const std::size_t depth : {65u, 1000u, 100000u}) {
    const std::string arrays = std::string(depth, '[') + std::string(depth, ']');
    for (const std::string& text : {arrays, "{\"y\":1,\"g\":2,\"detail\":" + arrays + "}",
                                    std::string(depth, '{'), "{\"failed\":" + arrays + "}"}) {
      const EvaluationResult r = CheckContract(text);
      EXPECT_FALSE(r.ok());
      EXPECT_NE(r.reason.find("nested deeper than 64 levels"), std::string::npos) << r.reason;
    }
  }
  // At the limit it is read; brackets inside strings do not count.
  const std::string at_limit = std::string(63, '[') + std::string(63, ']');
  EXPECT_TRUE(CheckContract("{\"y\":1,\"g\":2,\"detail\":" + at_limit + "}").ok());
  const EvaluationResult in_string =
      CheckContract("{\"y\":1,\"g\":2,\"detail\":\"" + std::string(100000, '[') + "\\\"\"}");
  EXPECT_TRUE(in_string.ok()) << in_string.reason;
}

TEST(CommandOutput, NumbersOutsideTheRangeOfADoubleFail) {
  for (const std::string& number : std::vector<std::string>{
           "1e999", "-1e999", "1.8e308", std::string(400, '9'), "123456789e99999999999"}) {
    for (const std::string& text : {"{\"y\":" + number + ",\"g\":0}",
                                    "{\"y\":1,\"g\":2,\"detail\":{\"x\":[" + number + "]}}"}) {
      const EvaluationResult r = CheckContract(text);
      EXPECT_FALSE(r.ok()) << text;
      EXPECT_NE(r.reason.find("outside the range of a double"), std::string::npos) << r.reason;
    }
  }
  // Underflow is zero; 2^64 and beyond integers are doubles.
  const EvaluationResult small = CheckContract("{\"y\":1e-999,\"g\":18446744073709551616}");
  ASSERT_TRUE(small.ok()) << small.reason;
  EXPECT_EQ(small.outputs[0].second, 0.0);
  EXPECT_EQ(small.outputs[1].second, 18446744073709551616.0);
}

TEST(CommandOutput, BytesThatAreNotUtf8FailWithAReadableReason) {
  for (const std::string bad :
       {"\xff", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xe2\x82"}) {
    for (const std::string& text :
         {"{\"failed\": \"temperature 30" + bad + "C\"}", "{\"y" + bad + "\":1,\"g\":2}",
          "{\"y\":1,\"g\":2,\"detail\":{\"note\":\"" + bad + "\"}}", bad}) {
      const EvaluationResult r = CheckContract(text);
      EXPECT_FALSE(r.ok());
      EXPECT_NE(r.reason.find("not UTF-8"), std::string::npos) << r.reason;
    }
  }
}

TEST(CommandOutput, NulAndControlCharactersNeverReachAReason) {
  const std::string nul(1, '\0');
  EXPECT_FALSE(CheckContract("{\"y\":1," + nul + "\"g\":2}").ok());
  EXPECT_FALSE(CheckContract(nul).ok());
  // nlohmann alone would stop at the NUL and accept what precedes it.
  const EvaluationResult trailing = CheckContract("{\"y\":1,\"g\":2}" + nul + "garbage");
  EXPECT_FALSE(trailing.ok());
  EXPECT_NE(trailing.reason.find("NUL byte (at byte 13"), std::string::npos) << trailing.reason;
  const EvaluationResult escaped = CheckContract("{\"failed\":\"a\\u0000b\\nc\\td\"}");
  EXPECT_EQ(escaped.reason, "a b c d");
  // An escaped NUL in detail is stored escaped.
  const EvaluationResult detail = CheckContract("{\"y\":1,\"g\":2,\"detail\":\"a\\u0000b\"}");
  ASSERT_TRUE(detail.ok());
  EXPECT_EQ(detail.detail_json, "\"a\\u0000b\"");
}

TEST(CommandOutput, SizeAndReasonLengthAreBounded) {
  CommandOutputLimits limits;
  limits.max_bytes = 1000;
  const EvaluationResult big =
      CheckContract("{\"y\":1,\"g\":2,\"detail\":\"" + std::string(2000, 'a') + "\"}", limits);
  EXPECT_FALSE(big.ok());
  EXPECT_NE(big.reason.find("more than 1000 bytes"), std::string::npos) << big.reason;
  const EvaluationResult long_reason =
      CheckContract("{\"failed\":\"" + std::string(100000, 'x') + "\"}");
  EXPECT_FALSE(long_reason.ok());
  EXPECT_LE(long_reason.reason.size(), 1000u);
  // Cut at a character boundary.
  const EvaluationResult wide = CheckContract("{\"failed\":\"" + [] {
    std::string s;
    for (int i = 0; i < 1000; ++i) s += "\xe6\x97\xa5";
    return s;
  }() + "\"}");
  EXPECT_TRUE(DumpsStrictly(wide.reason));
  EXPECT_LE(wide.reason.size(), 1000u);
}

TEST(CommandOutput, OrdinaryOutputsStillWork) {
  const EvaluationResult r =
      CheckContract("{\"g\": -0.5, \"y\": 2.5, \"detail\": {\"n\": [1, 2]}}\n");
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.outputs[0], (std::pair<std::string, double>{"y", 2.5}));
  EXPECT_EQ(r.outputs[1], (std::pair<std::string, double>{"g", -0.5}));
  EXPECT_EQ(r.detail_json, "{\"n\":[1,2]}");
  // A repeated key: the last one counts.
  EXPECT_EQ(CheckContract("{\"y\":1,\"y\":3,\"g\":0}").outputs[0].second, 3.0);
  EXPECT_NE(CheckContract("{\"y\":1}").reason.find("did not report output 'g'"), std::string::npos);
  EXPECT_NE(CheckContract("{\"y\":NaN,\"g\":0}").reason.find("non-finite"), std::string::npos);
  EXPECT_NE(CheckContract("").reason.find("malformed output"), std::string::npos);
  EXPECT_NE(CheckContract("{\"failed\":\"\"}").reason.find("without a reason"), std::string::npos);
  EXPECT_EQ(CheckContract("{\"failed\":\"trim did not converge\"}").reason,
            "trim did not converge");
}

TEST(OneLineUtf8, ReplacesInvalidBytesAndControlCharacters) {
  EXPECT_EQ(OneLineUtf8("a\nb\xff"
                        "c",
                        100),
            "a b\xEF\xBF\xBD"
            "c");
  EXPECT_EQ(OneLineUtf8("abcdef", 5), "ab\xE2\x80\xA6");
  EXPECT_EQ(OneLineUtf8("\xc3\xa9\xc3\xa9\xc3\xa9", 5), "\xc3\xa9\xE2\x80\xA6");
}

}  // namespace
}  // namespace rotorstudy::problem
