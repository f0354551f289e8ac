// `rotorstudy db copy` end to end: a database made by the binary (benchmark studies with an OLH
// sample, a kriging fit, a one-shot optimization, a sensitivity run, two EGO runs and a Pareto set)
// is copied into a real PostgreSQL cluster (tests/support/postgres_cluster.h) and into a new
// SQLite file; every view of the source (per study and global) is read on both sides with the
// same `rotorstudy query` and must be equal row by row, and so must every copied table. --study
// copies one study; a study that exists at the destination is refused with nothing written.
#include <fmt/format.h>
#include <sqlite3.h>

#include <algorithm>

#include "store/database.h"
#include "tests/cli/cli_fixture.h"
#include "tests/support/postgres_cluster.h"

namespace rotorstudy::testing {
namespace {

// Names of the views or tables of the source file (sqlite3 directly).
std::vector<std::string> Relations(const std::string& file, const char* type) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  std::vector<std::string> relations;
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db,
                     (std::string("SELECT name FROM sqlite_schema WHERE type = '") + type +
                      "' AND name NOT LIKE 'sqlite%' ORDER BY name")
                         .c_str(),
                     -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW) {
    relations.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)));
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return relations;
}

// The column names of a view or table at a destination (either backend), in order.
std::vector<std::string> Columns(store::Connection& db, const std::string& relation) {
  std::vector<std::string> names;
  store::Statement s = db.Prepare(
      db.backend() == store::Backend::kPostgres
          ? "SELECT column_name FROM information_schema.columns WHERE table_schema = 'main' AND "
            "table_name = ? ORDER BY ordinal_position"
          : "SELECT name FROM pragma_table_info(?)");
  s.Bind(1, relation);
  while (s.Step()) names.push_back(s.Text(0));
  return names;
}

// The rows of `columns` of `relation` (optionally one study's), in a total order both backends
// agree on (NULLs first, as SQLite sorts them), one line per row: integers, doubles as their
// shortest round-trip text, text, NULL; each value with its kind, so a REAL that came back as an
// INTEGER differs.
std::string Rows(store::Connection& db, const std::string& relation,
                 const std::vector<std::string>& columns, const std::string& where = "") {
  std::string list;
  std::string order;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    list += (c ? ", " : "") + std::string("\"") + columns[c] + "\"";
    order += (c ? ", " : "") + std::to_string(c + 1) + " NULLS FIRST";
  }
  store::Statement s = db.Prepare("SELECT " + list + " FROM main." + relation +
                                  (where.empty() ? "" : " WHERE " + where) + " ORDER BY " + order);
  std::string text;
  while (s.Step()) {
    for (int c = 0; c < s.ColumnCount(); ++c) {
      switch (s.Kind(c)) {
        case store::ColumnKind::kNull:
          text += "NULL";
          break;
        case store::ColumnKind::kInteger:
          text += "i" + std::to_string(s.Int(c));
          break;
        case store::ColumnKind::kReal:
          text += fmt::format("r{}", s.Double(c));
          break;
        default:
          text += "t" + s.Text(c);
      }
      text += '|';
    }
    text += '\n';
  }
  return text;
}

class DbCopy : public CliTest {
 protected:
  // The source database, made once for the test binary (the copies only read it).
  void SetUp() override {
    static ScratchDir dir("copy-source");
    static bool made = false;
    static bool failed = false;
    db_ = dir.File("source.db");
    if (!made) {
      made = true;
      MakeSource();
      failed = HasFatalFailure();
    } else if (failed) {
      FAIL() << "the source database could not be made (see the first test)";
    }
  }
  void MakeSource() {
    MustSucceed(Rs({"study", "create", "--spec", Example("branin.toml"), "--quiet"}));
    MustSucceed(Rs({"study", "create", "--spec", Example("zdt1_ego.toml"), "--quiet"}));
    MustSucceed(Rs({"study", "create", "--spec", Example("branin_ego.toml"), "--quiet"}));
    MustSucceed(Rs({"sample", "branin", "--olh", "20", "--iterations", "2", "--quiet"}));
    MustSucceed(Rs({"worker", "--until-idle", "--jobs", "2", "--quiet"}));
    MustSucceed(Rs({"fit", "branin", "--response", "f", "--surrogate", "kriging"}));
    MustSucceed(Rs({"optimize", "branin", "--fit", "1"}));
    MustSucceed(Rs({"worker", "--until-idle", "--quiet"}));
    MustSucceed(Rs({"optimize", "branin", "--run", "1"}));
    MustSucceed(Rs({"gsa", "branin", "--fit", "1"}));
    MustSucceed(Rs({"ego", "run", "branin-ego", "--jobs", "2", "--quiet"}));
    MustSucceed(Rs({"ego", "run", "zdt1-ego", "--jobs", "2", "--max-iterations", "2", "--quiet"}));
    MustSucceed(Rs({"pareto", "zdt1-ego"}));
    // A cancelled evaluation, so that unfinished queue states travel too.
    MustSucceed(Rs({"enqueue", "branin", "--point", "5,5"}));
    MustSucceed(Rs({"cancel", "branin"}));
    // An HHC run (issue 17, fast level): hhc_update and hhc_transfer rows, v_hhc_updates.
    const std::string hhc = WriteFile(
        "hhc.toml",
        "[study]\nname = \"hhc\"\nseed = 5\n[problem]\nkind = \"rotor\"\nconfiguration = 1\n"
        "variant = \"table9.1\"\nconditions = [\"bvi\"]\nfidelity = \"fast\"\n[noise]\n"
        "enabled = false\n[flaps]\nlayout = \"dual-servo\"\n[active]\nupdates = 2\n");
    MustSucceed(Rs({"study", "create", "--spec", hhc, "--quiet"}));
    MustSucceed(Rs({"enqueue", "hhc", "--design", "baseline", "--quiet"}));
    MustSucceed(Rs({"worker", "hhc", "--until-idle", "--quiet"}));
  }

  RunResult Query(const std::string& db, const std::string& sql) {
    return RunBinary({"--db", db, "query", "branin", "--csv", sql}, {}, dir_.path());
  }

  // Every view (per study and global) and every copied table of the source, equal row by row
  // at the destination; the number compared.
  int ExpectEqualViewsAndTables(const std::string& destination) {
    store::Connection source = store::Connection::Open(db_);
    store::Connection copy = store::Connection::Open(destination);
    int compared = 0;
    for (const char* type : {"view", "table"}) {
      for (const std::string& name : Relations(db_, type)) {
        if (name == "ego_driver") continue;  // a live lock, not copied
        const std::vector<std::string> columns = Columns(source, name);
        EXPECT_EQ(Columns(copy, name), columns) << name;
        EXPECT_EQ(Rows(source, name, columns), Rows(copy, name, columns)) << type << " " << name;
        ++compared;
      }
    }
    EXPECT_GE(compared, 45);
    return compared;
  }
};

TEST_F(DbCopy, EveryStudyToPostgresWithEveryViewAndTableEqual) {
  const std::string pg = PostgresCluster::Instance().NewDatabase();
  const RunResult copy = Rs({"db", "copy", "--from", db_, "--to", pg});
  MustSucceed(copy);
  EXPECT_NE(copy.out.find("copied 4 studies (branin, zdt1-ego, branin-ego, hhc)"),
            std::string::npos)
      << copy.out;
  // The history is there: not only equal, also not empty (the HHC run's rows among it).
  for (const char* view :
       {"v_evaluations", "v_best", "v_fits", "v_optimization", "v_sensitivity", "v_ego_progress",
        "v_pareto", "v_hhc_updates", "hhc_update", "hhc_transfer"}) {
    const RunResult n = Query(pg, std::string("SELECT count(*) AS n FROM main.") + view);
    MustSucceed(n);
    EXPECT_NE(n.out, "n\n0\n") << view;
  }
  ExpectEqualViewsAndTables(pg);
  // The copy is a working store: new rows get ids after the copied ones.
  MustSucceed(RunBinary(
      {"--db", pg, "sample", "branin", "--olh", "4", "--iterations", "1", "--augment", "--quiet"},
      {}, dir_.path()));
  MustSucceed(
      RunBinary({"--db", pg, "worker", "branin", "--until-idle", "--quiet"}, {}, dir_.path()));
  MustSucceed(RunBinary({"--db", pg, "ego", "status", "branin-ego"}, {}, dir_.path()));
  const RunResult count =
      Query(pg, "SELECT count(*) AS n FROM v_evaluations WHERE status = 'done'");
  const RunResult before =
      Query(db_, "SELECT count(*) AS n FROM v_evaluations WHERE status = 'done'");
  EXPECT_EQ(std::stoi(count.out.substr(2)), std::stoi(before.out.substr(2)) + 4) << count.out;
}

TEST_F(DbCopy, OneStudyWithStudy) {
  const std::string pg = PostgresCluster::Instance().NewDatabase();
  MustSucceed(Rs({"db", "copy", "--from", db_, "--to", pg, "--study", "zdt1-ego"}));
  const RunResult list = RunBinary({"--db", pg, "study", "list"}, {}, dir_.path());
  MustSucceed(list);
  EXPECT_NE(list.out.find("zdt1-ego"), std::string::npos) << list.out;
  EXPECT_EQ(list.out.find("branin"), std::string::npos) << list.out;
  // Its views hold exactly its rows of the source's views; the global views have its columns.
  store::Connection source = store::Connection::Open(db_);
  store::Connection copy = store::Connection::Open(pg);
  int compared = 0;
  for (const std::string& name : Relations(db_, "view")) {
    const bool of_hhc = name.size() > 4 && name.compare(name.size() - 4, 4, "_hhc") == 0;
    if (name.find("branin") != std::string::npos || of_hhc) {
      EXPECT_TRUE(Columns(copy, name).empty()) << name << " was copied";
      continue;
    }
    const std::vector<std::string> columns = Columns(copy, name);
    ASSERT_FALSE(columns.empty()) << name;
    const bool per_study = name.find("zdt1") != std::string::npos;
    const bool has_study = std::find(columns.begin(), columns.end(), "study") != columns.end();
    const std::string where = per_study || !has_study ? "" : "study = 'zdt1-ego'";
    const std::string rows = Rows(copy, name, columns);
    if (name == "v_optimization" || name == "v_sensitivity") {
      EXPECT_EQ(rows, "") << name << ": branin's rows stayed behind";
    } else if (name != "v_queue") {
      EXPECT_EQ(Rows(source, name, columns, where), rows) << name;
      // zdt1-ego's EGO fits are not stored, and a benchmark study has no HHC or active run.
      if (name != "v_fits" && name != "v_hhc_updates" && name != "v_active_runs") {
        EXPECT_NE(rows, "") << name;
      }
    }
    ++compared;
  }
  EXPECT_GE(compared, 8);
}

TEST_F(DbCopy, RefusesAStudyThatExistsAndWritesNothing) {
  const std::string pg = PostgresCluster::Instance().NewDatabase();
  MustSucceed(Rs({"db", "copy", "--from", db_, "--to", pg, "--study", "branin-ego"}));
  store::Connection db = store::Connection::Open(pg);
  const auto count = [&db](const char* table) {
    store::Statement s = db.Prepare(std::string("SELECT count(*) FROM main.") + table);
    return s.Step() ? s.Int(0) : -1;
  };
  const std::int64_t evaluations = count("evaluation");
  const std::int64_t points = count("design_point");
  const RunResult again = Rs({"db", "copy", "--from", db_, "--to", pg});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_EQ(LineCount(again.err), 1) << again.err;
  EXPECT_NE(again.err.find("study 'branin-ego' already exists"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("nothing was copied"), std::string::npos) << again.err;
  EXPECT_EQ(count("study"), 1);
  EXPECT_EQ(count("evaluation"), evaluations);
  EXPECT_EQ(count("design_point"), points);
  // Another name with the same views (branin.ego and branin-ego are both v_*_branin_ego).
  MustSucceed(
      RunBinary({"--db", pg, "study", "rename", "branin-ego", "branin.ego"}, {}, dir_.path()));
  const RunResult views = Rs({"db", "copy", "--from", db_, "--to", pg, "--study", "branin-ego"});
  EXPECT_EQ(views.exit_code, 1);
  EXPECT_NE(views.err.find("would share the views v_evaluations_branin_ego of study 'branin.ego'"),
            std::string::npos)
      << views.err;
  EXPECT_EQ(count("study"), 1);
  EXPECT_EQ(count("evaluation"), evaluations);
  const RunResult missing = Rs({"db", "copy", "--from", db_, "--to", pg, "--study", "nope"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("'nope' not found"), std::string::npos) << missing.err;
}

// SQLite to SQLite, and a second copy of a study whose points the destination already holds
// (its first copy deleted there): the points and results are reused, not duplicated.
TEST_F(DbCopy, SqliteToSqliteReusingPointsTheDestinationHolds) {
  const std::string file = dir_.File("copy.db");
  MustSucceed(Rs({"db", "copy", "--from", db_, "--to", file}));
  ExpectEqualViewsAndTables(file);
  Db copy(file);
  const long long points = copy.Int("SELECT count(*) FROM design_point");
  const long long results = copy.Int("SELECT count(*) FROM result");
  MustSucceed(RunBinary({"--db", file, "study", "delete", "branin", "--yes"}, {}, dir_.path()));
  const RunResult again = Rs({"db", "copy", "--from", db_, "--to", file, "--study", "branin"});
  MustSucceed(again);
  EXPECT_NE(again.out.find("results (21 reused)"), std::string::npos) << again.out;
  EXPECT_EQ(copy.Int("SELECT count(*) FROM design_point"), points);
  EXPECT_EQ(copy.Int("SELECT count(*) FROM result"), results);
  ExpectEqualViewsAndTables(file);
}

// Into a store that already uses the ids: the copied rows are renumbered, every reference follows,
// and every value of the study's views is the same but the ids.
TEST_F(DbCopy, IntoAStoreWithOtherStudiesRenumbersAndKeepsEveryValue) {
  const std::string file = dir_.File("busy.db");
  const auto at = [&](std::vector<std::string> args) {
    args.insert(args.begin(), {"--db", file});
    return RunBinary(args, {}, dir_.path());
  };
  MustSucceed(at({"study", "create", "--spec", Example("rosenbrock.toml"), "--quiet"}));
  MustSucceed(at({"sample", "rosenbrock4", "--olh", "20", "--iterations", "1", "--quiet"}));
  MustSucceed(at({"worker", "--until-idle", "--quiet"}));
  MustSucceed(at({"fit", "rosenbrock4", "--response", "f", "--surrogate", "poly"}));
  const RunResult copy = Rs({"db", "copy", "--from", db_, "--to", file, "--study", "branin"});
  MustSucceed(copy);
  EXPECT_EQ(copy.out.find("; 0 rows renumbered"), std::string::npos) << copy.out;
  store::Connection source = store::Connection::Open(db_);
  store::Connection busy = store::Connection::Open(file);
  for (const char* view :
       {"v_evaluations_branin", "v_best_branin", "v_fits", "v_sensitivity", "v_optimization"}) {
    std::vector<std::string> values;
    for (const std::string& c : Columns(source, view)) {
      if (c.size() < 3 || c.compare(c.size() - 3, 3, "_id") != 0) values.push_back(c);
    }
    const bool has_study = std::find(values.begin(), values.end(), "study") != values.end();
    const std::string where = has_study ? "study = 'branin'" : "";
    EXPECT_EQ(Rows(source, view, values, where), Rows(busy, view, values, where)) << view;
    EXPECT_NE(Rows(busy, view, values, where), "") << view;
  }
  // The references followed: the copied fit is rebuilt from its (renumbered) training rows, and
  // new rows of every kind get fresh ids.
  MustSucceed(at({"optimize", "branin", "--run", "1"}));
  MustSucceed(at({"sample", "branin", "--olh", "3", "--iterations", "1", "--augment", "--quiet"}));
  MustSucceed(at({"worker", "--until-idle", "--quiet"}));
  const RunResult fit =
      at({"fit", "branin", "--response", "f", "--surrogate", "kriging", "--json"});
  MustSucceed(fit);
  const std::size_t id_at = fit.out.find("\"id\":");
  ASSERT_NE(id_at, std::string::npos) << fit.out;
  const std::string fit_id = std::to_string(std::stoll(fit.out.substr(id_at + 5)));
  MustSucceed(
      at({"predict", "branin", "--fit", fit_id, "--points", WriteFile("p.csv", "x1,x2\n1,2\n")}));
  Db db(file);
  EXPECT_EQ(db.Int("SELECT count(*) FROM evaluation e JOIN study s USING (study_id) WHERE s.name = "
                   "'branin' AND e.status = 2"),
            24);
}

}  // namespace
}  // namespace rotorstudy::testing
