// The connection interface's promises (store/database.h) on each backend: transactions roll back
// unless committed, errors name the statement and carry a backend-neutral kind, read-only
// connections refuse writes, busy writers retry, values round-trip bit for bit, cached statements
// reset; and the PostgreSQL placeholder translation.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>

#include "engine/core/errors.h"
#include "store/postgres.h"
#include "tests/store/store_fixture.h"

namespace rotorstudy::store {
namespace {

class ConnectionContract : public ::testing::TestWithParam<Backend> {
 protected:
  ConnectionContract() : dir_("connection"), location_(NewTestDatabase(GetParam(), dir_)) {}
  rotorstudy::testing::ScratchDir dir_;
  std::string location_;
};
INSTANTIATE_TEST_SUITE_P(Backends, ConnectionContract, ::testing::ValuesIn(ContractBackends()),
                         BackendName);

TEST(PostgresPlaceholders, NumberedAndBareMarkersBecomeDollarNumbersOutsideLiterals) {
  int n = 0;
  EXPECT_EQ(PostgresPlaceholders("SELECT ?, ?, ?", &n), "SELECT $1, $2, $3");
  EXPECT_EQ(n, 3);
  EXPECT_EQ(PostgresPlaceholders("WHERE a = ?2 OR b = ?1 OR c = ?", &n),
            "WHERE a = $2 OR b = $1 OR c = $3");
  EXPECT_EQ(n, 3);
  EXPECT_EQ(PostgresPlaceholders("SELECT '?', \"a?\", ? -- ?\n/* ? */ , 'it''s ?', ?", &n),
            "SELECT '?', \"a?\", $1 -- ?\n/* ? */ , 'it''s ?', $2");
  EXPECT_EQ(n, 2);
  EXPECT_EQ(RedactedUri("postgresql://u:secret@host/db"), "postgresql://u:***@host/db");
  EXPECT_EQ(RedactedUri("postgresql://u@/db?host=/tmp/s"), "postgresql://u@/db?host=/tmp/s");
  EXPECT_EQ(BackendOf("postgres://x"), Backend::kPostgres);
  EXPECT_EQ(BackendOf("study.db"), Backend::kSqlite);
}

TEST_P(ConnectionContract, TransactionsRollBackUnlessCommitted) {
  Connection db = Connection::Open(location_);
  db.Exec("CREATE TABLE t (x BIGINT NOT NULL)");
  {
    Transaction tx(db);
    db.Exec("INSERT INTO t VALUES (1)");
  }
  {
    Transaction tx(db);
    db.Exec("INSERT INTO t VALUES (2)");
    tx.Commit();
  }
  EXPECT_THROW(
      {
        Transaction tx(db);
        db.Exec("INSERT INTO t VALUES (3)");
        db.Exec("INSERT INTO t VALUES (NULL)");
        tx.Commit();
      },
      StoreError);
  EXPECT_FALSE(db.InTransaction());
  Statement rows = db.Prepare("SELECT count(*), max(x) FROM t");
  ASSERT_TRUE(rows.Step());
  EXPECT_EQ(rows.Int(0), 1);
  EXPECT_EQ(rows.Int(1), 2);
}

TEST_P(ConnectionContract, ErrorsNameTheStatementAndCarryAKind) {
  Connection db = Connection::Open(location_);
  try {
    Statement s = db.Prepare("SELECT * FROM no_such_table");
    s.Step();  // PostgreSQL reports it when the statement runs
    FAIL();
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_table"), std::string::npos) << e.what();
  }
  db.Exec("CREATE TABLE t (x BIGINT PRIMARY KEY)");
  db.Exec("INSERT INTO t VALUES (1)");
  try {
    db.Exec("INSERT INTO t VALUES (1)");
    FAIL();
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreErrorKind::kConstraint) << e.what();
    EXPECT_FALSE(IsBusyError(e));
  }
  ConnectionOptions impatient;
  impatient.busy_timeout_ms = 1;
  Connection other = Connection::Open(location_, impatient);
  Transaction hold(db);
  try {
    Transaction second(other);
    FAIL();
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreErrorKind::kBusy) << e.what();
    EXPECT_TRUE(IsBusyError(e));
  }
}

TEST_P(ConnectionContract, ReadOnlyConnectionRefusesWrites) {
  Connection::Open(location_).Exec("CREATE TABLE t (x BIGINT)");
  ConnectionOptions options;
  options.read_only = true;
  Connection ro = Connection::Open(location_, options);
  EXPECT_FALSE(ro.writable());
  try {
    ro.Exec("INSERT INTO t VALUES (1)");
    FAIL();
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreErrorKind::kReadOnly) << e.what();
  }
}

TEST_P(ConnectionContract, ValuesRoundTripBitForBit) {
  Connection db = Connection::Open(location_);
  db.Exec("CREATE TABLE v (i BIGINT, d DOUBLE PRECISION, s TEXT)");
  const std::int64_t ints[] = {std::numeric_limits<std::int64_t>::min(), -1, 0,
                               std::numeric_limits<std::int64_t>::max()};
  const double doubles[] = {0.1 + 0.2, 1e-300, -2.5e300, 5e-324, 1.0 / 3.0, 123456789.123456789};
  for (int k = 0; k < 4; ++k) {
    Statement insert = db.Cached("INSERT INTO v VALUES (?, ?, ?)");
    insert.Bind(1, ints[k]).Bind(2, doubles[k]).Bind(3, std::string("ünïcødé ' \" ? ") + "x");
    insert.Run();
  }
  Statement nulls = db.Prepare("INSERT INTO v VALUES (?, ?, ?)");
  nulls.BindNull(1).BindNull(2).BindNull(3);
  nulls.Run();
  EXPECT_EQ(db.Changes(), 1);
  Statement rows = db.Prepare("SELECT i, d, s FROM v ORDER BY i");
  int k = 0;
  while (rows.Step()) {
    if (rows.IsNull(0)) {
      EXPECT_EQ(rows.Kind(1), ColumnKind::kNull);
      EXPECT_FALSE(rows.OptionalText(2).has_value());
      continue;
    }
    EXPECT_EQ(rows.Kind(0), ColumnKind::kInteger);
    EXPECT_EQ(rows.Kind(1), ColumnKind::kReal);
    EXPECT_EQ(rows.Kind(2), ColumnKind::kText);
    EXPECT_EQ(rows.Int(0), ints[k]);
    const double d = rows.Double(1);
    EXPECT_EQ(std::memcmp(&d, &doubles[k], sizeof d), 0) << doubles[k] << " came back as " << d;
    EXPECT_EQ(rows.Text(2), "ünïcødé ' \" ? x");
    ++k;
  }
  EXPECT_EQ(k, 4);
  // A comparison is an integer 1 or 0 on both backends.
  Statement truth = db.Prepare("SELECT 1 = 1, 1 = 2");
  ASSERT_TRUE(truth.Step());
  EXPECT_EQ(truth.Int(0), 1);
  EXPECT_EQ(truth.Int(1), 0);
}

TEST_P(ConnectionContract, CachedStatementsAreResetBetweenUses) {
  Connection db = Connection::Open(location_);
  for (int i = 0; i < 3; ++i) {
    Statement s = db.Cached("SELECT CAST(? AS BIGINT) + 1");
    s.Bind(1, i);
    ASSERT_TRUE(s.Step());
    EXPECT_EQ(s.Int(0), i + 1);
    EXPECT_FALSE(s.Step());
  }
}

TEST_P(ConnectionContract, ConcurrentWritersAllSucceedWithRetry) {
  Connection::Open(location_).Exec("CREATE TABLE t (x BIGINT)");
  constexpr int kThreads = 4;
  constexpr int kInserts = 100;
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] {
      try {
        Connection db = Connection::Open(location_);
        for (int k = 0; k < kInserts; ++k) {
          WithRetry([&] {
            Transaction tx(db);
            Statement insert = db.Cached("INSERT INTO t VALUES (?)");
            insert.Bind(1, i * kInserts + k);
            insert.Run();
            tx.Commit();
          });
        }
      } catch (const std::exception&) {
        ++failures;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0);
  Connection db = Connection::Open(location_);
  Statement count = db.Prepare("SELECT count(DISTINCT x) FROM t");
  count.Step();
  EXPECT_EQ(count.Int(0), kThreads * kInserts);
}

TEST_P(ConnectionContract, TheDatabaseClockIsUnixSeconds) {
  Connection db = Connection::Open(location_);
  EnsureCurrentSchema(db);  // PostgreSQL's julianday() comes with the schema
  const double now = DatabaseNow(db);
  const double host = static_cast<double>(std::time(nullptr));
  EXPECT_NEAR(now, host, 5.0);
}

}  // namespace
}  // namespace rotorstudy::store
