// Generated views: one typed column per variable and output, best rows per objective, global
// unions across studies, scoped TEMP views on a read-only connection; on SQLite, and on
// PostgreSQL in store_views_contract_test.
#include "store/views.h"

#include <gtest/gtest.h>

#include "engine/core/errors.h"
#include "store/query.h"
#include "store/queue.h"
#include "store/schema.h"
#include "tests/store/store_fixture.h"

namespace rotorstudy::store {

class ViewsTest : public ContractTest {
 protected:
  void Evaluate(const StudyRecord& study,
                const std::vector<std::pair<DesignVector, double>>& points, double g = -1.0) {
    for (const auto& [x, f] : points) Enqueue(db_, study, {x}, {});
    while (auto claim = ClaimNext(db_, ClaimRequest{study.id, "w", "h", 60.0})) {
      double f = 0;
      for (const auto& [x, value] : points) {
        if (x == claim->x) f = value;
      }
      WriteBack(db_, *claim, EvaluationResult::Ok({{"f", f}, {"g", g}}),
                {"test:quadratic:v1", "default", 0.0});
    }
  }
  bool postgres() const { return GetParam() == Backend::kPostgres; }
  // SQLite's storage class of a view column's value; on PostgreSQL the column's declared type
  // as SQLite would name it ('real' for double precision), 'null' for a NULL value.
  std::string TypeOf(RawDb& raw, const std::string& column, const std::string& from) {
    if (!postgres()) return raw.Text("SELECT typeof(" + column + ") FROM " + from);
    if (raw.Int("SELECT count(*) FROM (SELECT " + column + " AS c FROM " + from +
                ") AS q WHERE c IS NULL") > 0) {
      return "null";
    }
    const std::string type =
        raw.Text("SELECT CAST(pg_typeof(" + column + ") AS text) FROM " + from);
    return type == "double precision" ? "real" : type;
  }
};
INSTANTIATE_TEST_SUITE_P(Backends, ViewsTest, ::testing::ValuesIn(ContractBackends()), BackendName);

TEST_P(ViewsTest, EvaluationsViewHasOneTypedColumnPerVariableAndOutput) {
  const StudyRecord study = MakeStudy();
  Evaluate(study, {{study.space.MakeVector({0.25, -0.5}), 2.0}});
  RawDb raw(path_);
  for (const char* column : {"x1", "x2", "f", "g"}) {
    EXPECT_EQ(TypeOf(raw, column, "v_evaluations_demo"), "real") << column;
  }
  EXPECT_EQ(raw.Real("SELECT x2 FROM v_evaluations_demo"), -0.5);
  EXPECT_EQ(raw.Text("SELECT status FROM v_evaluations_demo"), "done");
}

TEST_P(ViewsTest, BestViewPicksTheSmallestFeasibleObjective) {
  const StudyRecord study = MakeStudy();
  Evaluate(study, {{study.space.MakeVector({0.1, 0.0}), 3.0},
                   {study.space.MakeVector({0.2, 0.0}), 1.0},
                   {study.space.MakeVector({0.3, 0.0}), 2.0}});
  RawDb raw(path_);
  EXPECT_EQ(raw.Real("SELECT value FROM v_best_demo WHERE objective = 'f'"), 1.0);
  EXPECT_EQ(raw.Real("SELECT x1 FROM v_best_demo"), 0.2);
}

TEST_P(ViewsTest, InfeasibleEvaluationsAreNeverBest) {
  const StudyRecord study = MakeStudy();
  Evaluate(study, {{study.space.MakeVector({0.1, 0.0}), 1.0}}, /*g=*/0.5);
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM v_best_demo"), 0);
  EXPECT_EQ(raw.Int("SELECT feasible FROM v_evaluations_demo"), 0);
}

TEST_P(ViewsTest, GlobalViewsUnionEveryStudyWithAStudyColumn) {
  const StudyRecord a = MakeStudy("a");
  StudyDefinition d = TwoVariableStudy("b.other-name");
  d.space = DesignSpace({{"y", 0.0, 1.0, "-", ""}});
  CreateStudy(db_, d);
  const StudyRecord b = LoadStudy(db_, "b.other-name");
  Evaluate(a, {{a.space.MakeVector({0.1, 0.1}), 5.0}});
  Evaluate(b, {{b.space.MakeVector({0.7}), 4.0}});
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM v_evaluations"), 2);
  EXPECT_EQ(raw.Real("SELECT y FROM v_evaluations WHERE study = 'b.other-name'"), 0.7);
  EXPECT_EQ(TypeOf(raw, "y", "v_evaluations WHERE study = 'a'"), "null");
  // (PostgreSQL writes a double without SQLite's ".0".)
  EXPECT_EQ(raw.Column("SELECT study || ':' || value FROM v_best ORDER BY study"),
            postgres() ? "a:5\nb.other-name:4\n" : "a:5.0\nb.other-name:4.0\n");
  EXPECT_EQ(raw.Int("SELECT count(*) FROM v_evaluations_b_other_name"), 1);
}

// PostgreSQL types a UNION's columns pairwise: two studies without `y` before the one with it
// made the padding NULLs text, and creating the third study failed ("UNION types text and double
// precision cannot be matched"); the padding carries the column's type now.
TEST_P(ViewsTest, GlobalViewsPadAColumnTwoEarlierStudiesLack) {
  const StudyRecord a = MakeStudy("a");
  const StudyRecord b = MakeStudy("b");
  StudyDefinition d = TwoVariableStudy("c");
  d.space = DesignSpace({{"y", 0.0, 1.0, "-", ""}});
  CreateStudy(db_, d);
  const StudyRecord c = LoadStudy(db_, "c");
  Evaluate(a, {{a.space.MakeVector({0.1, 0.1}), 5.0}});
  Evaluate(c, {{c.space.MakeVector({0.7}), 4.0}});
  RawDb raw(path_);
  EXPECT_EQ(raw.Real("SELECT y FROM v_evaluations WHERE study = 'c'"), 0.7);
  EXPECT_EQ(TypeOf(raw, "y", "v_evaluations WHERE study = 'a'"), "null");
  EXPECT_EQ(TypeOf(raw, "y", "v_evaluations WHERE study = 'c'"), "real");
  EXPECT_EQ(raw.Real("SELECT x1 FROM v_evaluations WHERE study = 'a'"), 0.1);
  EXPECT_EQ(raw.Column("SELECT study FROM v_best ORDER BY study"), "a\nc\n");
}

TEST_P(ViewsTest, SlugCollisionIsRefused) {
  MakeStudy("a-b");
  EXPECT_THROW(MakeStudy("a.b"), InputError);
}

TEST_P(ViewsTest, ReservedColumnNamesAreRefused) {
  StudyDefinition d = TwoVariableStudy("bad");
  d.space = DesignSpace({{"status", 0.0, 1.0, "-", ""}});
  EXPECT_THROW(CreateStudy(db_, d), SpecError);
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM study"), 0);
}

TEST_P(ViewsTest, ScopedQueryConnectionSeesOneStudyAndRefusesWrites) {
  const StudyRecord a = MakeStudy("a");
  const StudyRecord b = MakeStudy("b");
  Evaluate(a, {{a.space.MakeVector({0.1, 0.1}), 5.0}});
  Evaluate(b, {{b.space.MakeVector({0.2, 0.2}), 6.0}, {b.space.MakeVector({0.3, 0.3}), 7.0}});
  Connection ro = OpenReadOnlyForQuery(path_, "b");
  long long rows = 0;
  std::vector<std::string> columns;
  RunQuery(ro, "SELECT * FROM v_evaluations", [&](const auto& cols, const auto&) {
    columns = cols;
    ++rows;
  });
  EXPECT_EQ(rows, 2);
  EXPECT_EQ(std::count(columns.begin(), columns.end(), "study"), 0);
  EXPECT_EQ(std::count(columns.begin(), columns.end(), "x1"), 1);
  double best = 0;
  RunQuery(ro, "SELECT value FROM v_best",
           [&](const auto&, const auto& row) { best = row[0].real; });
  EXPECT_EQ(best, 6.0);
  for (const char* write :
       {"DELETE FROM evaluation", "UPDATE study SET name = 'x'", "DROP TABLE result",
        "CREATE TABLE t (x)", "PRAGMA user_version = 7", "ATTACH DATABASE '/tmp/x.db' AS x",
        "INSERT INTO result_value VALUES (1, 'a', 1)"}) {
    EXPECT_THROW(RunQuery(ro, write, [](const auto&, const auto&) {}), InputError) << write;
  }
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM evaluation"), 3);
  Connection check = Connection::Open(path_);
  EXPECT_EQ(SchemaVersion(check), LatestSchemaVersion());
}

}  // namespace rotorstudy::store
