// Migration 0006 (issue 10, item 1): a schema-5 database in which three command studies shared
// one result (the same program with its variables declared as (a, b), as (b, a), and with an
// extra output h) upgrades so that every result stays with the problem that produced it: the
// (a, b) study keeps its value, the other two are queued again and then get their own outcome.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/cli/cli_fixture.h"

namespace rotorstudy::testing {

class IdentityUpgradeCli : public CliTest {
 protected:
  void SetUp() override {
    std::filesystem::copy_file(SourceDir() + "/tests/data/schema_v5.db", db_);
  }
  std::string Status(const std::string& study) {
    return Db(db_).Text(
        "SELECT st.name FROM evaluation e JOIN study s USING (study_id) JOIN evaluation_status st "
        "ON st.code = e.status WHERE s.name = '" +
        study + "'");
  }
  double F(const std::string& study) {
    return Db(db_).Real(
        "SELECT r.f FROM evaluation e JOIN study s USING (study_id) JOIN result r ON r.result_id "
        "= e.result_id WHERE s.name = '" +
        study + "'");
  }
};

TEST_F(IdentityUpgradeCli, TheFixtureHoldsTheSharedResult) {
  // What the old identity did: three studies, one point, one result.
  Db db(db_);
  ASSERT_EQ(db.Int("PRAGMA user_version"), 5);
  EXPECT_EQ(db.Int("SELECT count(DISTINCT e.point_id) FROM evaluation e JOIN study s USING "
                   "(study_id) WHERE s.name IN ('order-ab', 'order-ba', 'extra-h')"),
            1);
  EXPECT_EQ(db.Int("SELECT sum(cached) FROM evaluation e JOIN study s USING (study_id) WHERE "
                   "s.name IN ('order-ba', 'extra-h')"),
            2);
}

TEST_F(IdentityUpgradeCli, UpgradeKeepsEachResultWithItsOwnProblem) {
  MustSucceed(Rs({"db", "upgrade"}));
  {
    Db db(db_);
    EXPECT_EQ(db.IntegrityCheck(), "ok");
    EXPECT_EQ(db.Int("SELECT count(*) FROM study WHERE kind = 'command' AND evaluator_identity "
                     "LIKE 'command:v1%'"),
              0);
    // Three problems, three points now.
    EXPECT_EQ(db.Int("SELECT count(DISTINCT e.point_id) FROM evaluation e JOIN study s USING "
                     "(study_id) WHERE s.name IN ('order-ab', 'order-ba', 'extra-h')"),
              3);
  }
  // The study that computed the value keeps it; the others are queued again.
  EXPECT_EQ(Status("order-ab"), "done");
  EXPECT_DOUBLE_EQ(F("order-ab"), 0.25);
  EXPECT_EQ(Status("order-ba"), "queued");
  EXPECT_EQ(Status("extra-h"), "queued");
  // The fixture's other studies are untouched.
  EXPECT_EQ(Db(db_).Int("SELECT count(*) FROM evaluation e JOIN study s USING (study_id) WHERE "
                        "s.name = 'branin' AND e.status = 2"),
            9);

  MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
  EXPECT_EQ(Status("order-ba"), "done");
  EXPECT_DOUBLE_EQ(F("order-ba"), 0.75);   // b = 0.25, a = 0.75
  EXPECT_EQ(Status("extra-h"), "failed");  // the program never reports h
  EXPECT_NE(Db(db_)
                .Text("SELECT e.error FROM evaluation e JOIN study s USING (study_id) WHERE "
                      "s.name = 'extra-h'")
                .find("'h'"),
            std::string::npos);
  // Enqueueing the same design again changes nothing: each study has its own answer.
  MustSucceed(Rs({"enqueue", "order-ba", "--point", "0.25,0.75"}));
  EXPECT_DOUBLE_EQ(F("order-ba"), 0.75);
}

}  // namespace rotorstudy::testing
