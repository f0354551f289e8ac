// `rotorstudy query` against hostile or huge SQL: functions that expose or register pointers are
// refused, a statement that runs past --timeout is interrupted, and rows are streamed (memory
// stays bounded for millions of rows in every output format).
#include <gtest/gtest.h>

#include "tests/cli/limits_fixture.h"

namespace rotorstudy::testing {

class QueryLimitsCli : public LimitsCli {
 protected:
  void SetUp() override {
    MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml")}));
    MustSucceed(Rs({"sample", "branin", "--olh", "5"}));
    MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  }
};

TEST_F(QueryLimitsCli, FunctionsThatExposeOrRegisterPointersAreRefused) {
  // fts3_tokenizer(name) returns the address of a tokenizer module; fts3_tokenizer(name, blob)
  // installs one from an address (this build has SQLITE_ENABLE_FTS3_TOKENIZER); fts5(ptr) takes
  // a pointer; load_extension runs foreign code. Any spelling, any position in the statement.
  for (const char* sql :
       {"SELECT fts3_tokenizer('simple')", "SELECT hex(fts3_tokenizer('porter'))",
        "SELECT typeof(FTS3_Tokenizer('unicode61'))",
        "SELECT fts3_tokenizer('evil', X'4141414141414141')",
        "SELECT f FROM v_evaluations WHERE length(fts3_tokenizer('simple')) > 0",
        "WITH t(p) AS (SELECT fts3_tokenizer('simple')) SELECT p FROM t", "SELECT fts5(NULL)",
        "SELECT load_extension('/nonexistent/libevil.so')",
        "SELECT load_extension('/nonexistent/libevil.so', 'sqlite3_evil_init')"}) {
    for (const char* format : {"--csv", "--json", ""}) {
      std::vector<std::string> args = {"query", "branin", sql};
      if (*format) args.push_back(format);
      const RunResult r = Rs(args);
      EXPECT_EQ(r.exit_code, 1) << sql << "\n" << r.out;
      EXPECT_EQ(LineCount(r.err), 1) << sql << ": " << r.err;
      EXPECT_NE(r.err.find("is not allowed in a query"), std::string::npos) << sql << ": " << r.err;
      EXPECT_EQ(r.out, "") << sql;
    }
  }
  // Ordinary functions still work.
  const RunResult ok =
      Rs({"query", "branin", "SELECT count(*), round(min(f), 3), hex('a') FROM v_evaluations",
          "--csv"});
  MustSucceed(ok);
  EXPECT_NE(ok.out.find("5,"), std::string::npos) << ok.out;
}

TEST_F(QueryLimitsCli, AStatementPastTheTimeoutIsInterrupted) {
  // Endless recursive CTEs: one that never returns a row, one that streams rows forever.
  for (const char* sql :
       {"WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c) SELECT count(*) FROM c",
        "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c) SELECT x FROM c"}) {
    for (const char* format : {"--csv", "--json", ""}) {
      std::vector<std::string> args = {"query", "branin", sql, "--timeout", "0.5"};
      if (*format) args.push_back(format);
      const RunResult r = RsLimited({}, args, "/dev/null");
      EXPECT_EQ(r.exit_code, 1) << sql;
      EXPECT_EQ(LineCount(r.err), 1) << r.err;
      EXPECT_NE(r.err.find("ran longer than --timeout 0.5 s and was interrupted"),
                std::string::npos)
          << r.err;
    }
  }
  // The default (60 s) does not get in the way of an ordinary query.
  MustSucceed(Rs({"query", "branin", "SELECT count(*) FROM v_evaluations"}));
}

TEST_F(QueryLimitsCli, TimeoutIsValidated) {
  for (const char* bad : {"0", "-1", "abc", "nan", "inf", "86401", "1e12"}) {
    const RunResult r = Rs({"query", "branin", "SELECT 1", "--timeout", bad});
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--timeout"), std::string::npos) << r.err;
  }
  MustSucceed(Rs({"query", "branin", "SELECT 1", "--timeout", "0.01"}));
  MustSucceed(Rs({"query", "branin", "SELECT 1", "--timeout", "86400"}));
}

// A million rows in each format with the process's data segment limited to far less than the
// old code held for them (it kept every row, ~300 bytes each, before printing): the output is
// complete, so nothing was held.
TEST_F(QueryLimitsCli, MillionsOfRowsStreamInBoundedMemory) {
  const std::string sql =
      "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c WHERE x < 1000000) "
      "SELECT x, x + 0.5 AS half, printf('row-%d', x) AS label FROM c";
  const std::string out = dir_.File("rows.out");
  for (const char* format : {"--csv", "--json", ""}) {
    std::vector<std::string> args = {"query", "branin", sql};
    if (*format) args.push_back(format);
    const RunResult r = RsLimited({"--data=100000000"}, args, out);
    ASSERT_EQ(r.exit_code, 0) << format << ": " << r.err;
    std::ifstream in(out);
    std::string line, last;
    long long lines = 0;
    while (std::getline(in, line)) {
      ++lines;
      if (line != "]") last = line;
    }
    const std::string f = format;
    if (f == "--csv") {
      EXPECT_EQ(lines, 1000001);
      EXPECT_EQ(last, "1000000,1000000.5,row-1000000");
    } else if (f == "--json") {
      EXPECT_EQ(lines, 1000002);
      EXPECT_EQ(last, " {\"x\": 1000000, \"half\": 1000000.5, \"label\": \"row-1000000\"}");
    } else {
      EXPECT_EQ(lines, 1000002);  // header, rule, rows
      EXPECT_NE(last.find("row-1000000"), std::string::npos) << last;
    }
  }
}

TEST_F(QueryLimitsCli, TableWidthsComeFromTheFirstThousandRowsAndNothingIsCut) {
  const RunResult r =
      Rs({"query", "branin",
          "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c WHERE x < 1500) "
          "SELECT x, CASE WHEN x = 1400 THEN 'a-label-wider-than-the-first-rows' ELSE 'ab' END AS "
          "label FROM c"});
  MustSucceed(r);
  std::istringstream lines(r.out);
  std::string header, rule, line;
  std::getline(lines, header);
  std::getline(lines, rule);
  EXPECT_EQ(header, "   x  label");
  EXPECT_EQ(rule, "----  -----");
  int count = 0;
  bool seen = false;
  while (std::getline(lines, line)) {
    ++count;
    if (line == "1400  a-label-wider-than-the-first-rows") seen = true;
  }
  EXPECT_EQ(count, 1500);
  EXPECT_TRUE(seen) << r.out.substr(0, 200);
}

}  // namespace rotorstudy::testing
