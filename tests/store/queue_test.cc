// The queue protocol on a real database (an SQLite file; a PostgreSQL cluster in
// store_queue_contract_test): claims, leases, expiry, attempt caps, write-back once,
// the identity cache, release, cancel and retry.
#include "store/queue.h"

#include <gtest/gtest.h>

#include <thread>

#include "engine/core/errors.h"
#include "tests/store/store_fixture.h"

namespace rotorstudy::store {
namespace {

ClaimRequest Request(double lease_s = 60.0) {
  ClaimRequest r;
  r.worker = "test-worker";
  r.host = "test-host";
  r.lease_s = lease_s;
  return r;
}

EvaluationResult OkResult(double f, double g) { return EvaluationResult::Ok({{"f", f}, {"g", g}}); }

// Only typed result columns: on PostgreSQL the write-back is one statement (postgres_queue.h).
EvaluationResult TypedResult(double f) { return EvaluationResult::Ok({{"f", f}}); }

Provenance TestProvenance() { return {"test:quadratic:v1", "default", 0.01}; }

bool Always() { return true; }

}  // namespace

class QueueTest : public ContractTest {};
INSTANTIATE_TEST_SUITE_P(Backends, QueueTest, ::testing::ValuesIn(ContractBackends()), BackendName);

TEST_P(QueueTest, ClaimTakesHighestPriorityThenOldest) {
  const StudyRecord study = MakeStudy();
  const DesignSpace& space = study.space;
  EnqueueOptions low;
  Enqueue(db_, study, {space.MakeVector({0.1, 0.0}), space.MakeVector({0.2, 0.0})}, low);
  EnqueueOptions high;
  high.priority = 5;
  const auto urgent = Enqueue(db_, study, {space.MakeVector({0.3, 0.0})}, high);
  const auto first = ClaimNext(db_, Request());
  ASSERT_TRUE(first);
  EXPECT_EQ(first->evaluation_id, urgent[0].evaluation_id);
  const auto second = ClaimNext(db_, Request());
  ASSERT_TRUE(second);
  EXPECT_DOUBLE_EQ(second->x[0], 0.1);
  EXPECT_EQ(second->attempt, 1);
}

TEST_P(QueueTest, EmptyQueueClaimsNothing) {
  MakeStudy();
  EXPECT_FALSE(ClaimNext(db_, Request()));
}

TEST_P(QueueTest, WriteBackStoresResultAndStatusTogether) {
  const StudyRecord study = MakeStudy();
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5})}, {});
  const auto claim = ClaimNext(db_, Request());
  ASSERT_TRUE(claim);
  EXPECT_EQ(WriteBack(db_, *claim, OkResult(1.5, -0.2), TestProvenance()),
            WriteBackStatus::kApplied);
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT status FROM evaluation"), 2);
  EXPECT_EQ(raw.Real("SELECT f FROM result"), 1.5);
  // g is not a typed column of the result table: it is a result_value row.
  EXPECT_EQ(raw.Real("SELECT value FROM result_value WHERE name = 'g'"), -0.2);
  EXPECT_EQ(raw.Text("SELECT outcome FROM evaluation_attempt"), "done");
  EXPECT_EQ(raw.Int("SELECT count(*) FROM v_evaluations_demo WHERE status = 'done' AND f = 1.5 "
                    "AND g = -0.2 AND feasible = 1"),
            1);
}

TEST_P(QueueTest, TypedWriteBackStoresResultStatusAndAttemptTogether) {
  const StudyRecord study = MakeStudy();
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5})}, {});
  const auto claim = ClaimNext(db_, Request());
  ASSERT_TRUE(claim);
  EXPECT_EQ(WriteBack(db_, *claim, TypedResult(1.25), TestProvenance()), WriteBackStatus::kApplied);
  EXPECT_EQ(WriteBack(db_, *claim, TypedResult(2.0), TestProvenance()),
            WriteBackStatus::kAlreadyFinished);
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT status FROM evaluation"), 2);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM result"), 1);
  EXPECT_EQ(raw.Real("SELECT f FROM result"), 1.25);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM evaluation e JOIN result r ON r.result_id = "
                    "e.result_id WHERE e.cached = 0 AND e.error IS NULL AND e.claim_token IS NULL "
                    "AND e.lease_expires_at IS NULL AND e.finished_at IS NOT NULL AND r.worker = "
                    "'test-worker' AND r.evaluation_id = e.evaluation_id AND r.reason = '' AND "
                    "r.detail_json IS NULL AND r.wall_time_s = 0.01"),
            1);
  EXPECT_EQ(raw.Column("SELECT outcome FROM evaluation_attempt ORDER BY attempt"),
            "done\n");  // the second, superseded write-back finds no open attempt
}

TEST_P(QueueTest, TypedFailedWriteBackKeepsItsReason) {
  const StudyRecord study = MakeStudy();
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5})}, {});
  const auto claim = ClaimNext(db_, Request());
  ASSERT_TRUE(claim);
  EXPECT_EQ(WriteBack(db_, *claim, EvaluationResult::Failed("no trim"), TestProvenance()),
            WriteBackStatus::kApplied);
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT status FROM evaluation"), 3);
  EXPECT_EQ(raw.Text("SELECT error FROM evaluation"), "no trim");
  EXPECT_EQ(raw.Text("SELECT reason FROM result WHERE status = 'failed'"), "no trim");
  EXPECT_EQ(raw.Text("SELECT outcome || ':' || reason FROM evaluation_attempt"), "failed:no trim");
}

TEST_P(QueueTest, WriteBackAndClaimNextFinishesOneAndClaimsTheNext) {
  const StudyRecord study = MakeStudy();
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5}), study.space.MakeVector({0.25, 0.75})},
          {});
  std::optional<Claim> held = ClaimNext(db_, Request());
  ASSERT_TRUE(held);
  const Claim first = *held;
  WriteBackAndClaim step = WriteBackAndClaimNext(db_, first, TypedResult(3.5), TestProvenance(),
                                                 Request(), Always, held);
  EXPECT_EQ(step.status, WriteBackStatus::kApplied);
  EXPECT_TRUE(step.claim_tried);
  ASSERT_TRUE(step.next);
  ASSERT_TRUE(held);
  EXPECT_EQ(held->evaluation_id, step.next->evaluation_id);
  EXPECT_NE(step.next->evaluation_id, first.evaluation_id);
  EXPECT_EQ(step.next->x[0], 0.25);
  EXPECT_EQ(step.next->x[1], 0.75);
  EXPECT_EQ(step.next->attempt, 1);
  EXPECT_FALSE(step.next->cached_result_id);
  EXPECT_TRUE(RenewLease(db_, *step.next, 60.0));
  RawDb raw(path_);
  EXPECT_EQ(raw.Column("SELECT status FROM evaluation ORDER BY evaluation_id"), "2\n1\n");
  EXPECT_EQ(raw.Real("SELECT f FROM result"), 3.5);
  EXPECT_EQ(raw.Column("SELECT coalesce(outcome, 'open') FROM evaluation_attempt ORDER BY "
                       "evaluation_id"),
            "done\nopen\n");
  // The last one: written back, and nothing left to claim.
  const Claim second = *step.next;
  step = WriteBackAndClaimNext(db_, second, TypedResult(4.5), TestProvenance(), Request(), Always,
                               held);
  EXPECT_EQ(step.status, WriteBackStatus::kApplied);
  EXPECT_TRUE(step.claim_tried);
  EXPECT_FALSE(step.next);
  EXPECT_FALSE(held);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM evaluation WHERE status = 2"), 2);
}

TEST_P(QueueTest, WriteBackAndClaimNextClaimsOnlyWhenWanted) {
  const StudyRecord study = MakeStudy();
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5}), study.space.MakeVector({0.25, 0.75})},
          {});
  std::optional<Claim> held = ClaimNext(db_, Request());
  ASSERT_TRUE(held);
  const Claim first = *held;
  const WriteBackAndClaim step = WriteBackAndClaimNext(
      db_, first, TypedResult(1.0), TestProvenance(), Request(), [] { return false; }, held);
  EXPECT_EQ(step.status, WriteBackStatus::kApplied);
  EXPECT_FALSE(step.claim_tried);
  EXPECT_FALSE(step.next);
  EXPECT_FALSE(held);
  RawDb raw(path_);
  EXPECT_EQ(raw.Column("SELECT status FROM evaluation ORDER BY evaluation_id"), "2\n0\n");
}

TEST_P(QueueTest, WriteBackAndClaimNextWithAnUntypedOutputKeepsItsValueRow) {
  const StudyRecord study = MakeStudy();
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5}), study.space.MakeVector({0.25, 0.75})},
          {});
  std::optional<Claim> held = ClaimNext(db_, Request());
  const Claim first = *held;
  const WriteBackAndClaim step = WriteBackAndClaimNext(db_, first, OkResult(1.5, -0.2),
                                                       TestProvenance(), Request(), Always, held);
  EXPECT_EQ(step.status, WriteBackStatus::kApplied);
  ASSERT_TRUE(step.next);
  RawDb raw(path_);
  EXPECT_EQ(raw.Real("SELECT value FROM result_value WHERE name = 'g'"), -0.2);
  EXPECT_EQ(raw.Column("SELECT status FROM evaluation ORDER BY evaluation_id"), "2\n1\n");
}

TEST_P(QueueTest, WriteBackAndClaimNextCompletesItsOwnExpiredClaimOnce) {
  // A slow worker whose lease ran out writes back and claims in one step: its evaluation is
  // finished by the write-back, not expired by the claim, and the other one is claimed.
  const StudyRecord study = MakeStudy();
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5}), study.space.MakeVector({0.25, 0.75})},
          {});
  std::optional<Claim> held = ClaimNext(db_, Request(0.05));
  ASSERT_TRUE(held);
  const Claim slow = *held;
  std::this_thread::sleep_for(std::chrono::milliseconds(120));
  const WriteBackAndClaim step =
      WriteBackAndClaimNext(db_, slow, TypedResult(2.5), TestProvenance(), Request(), Always, held);
  EXPECT_EQ(step.status, WriteBackStatus::kApplied);
  ASSERT_TRUE(step.next);
  EXPECT_NE(step.next->evaluation_id, slow.evaluation_id);
  RawDb raw(path_);
  EXPECT_EQ(raw.Column("SELECT status FROM evaluation ORDER BY evaluation_id"), "2\n1\n");
  EXPECT_EQ(raw.Column("SELECT coalesce(outcome, 'open') FROM evaluation_attempt ORDER BY "
                       "evaluation_id"),
            "done\nopen\n");
  EXPECT_EQ(raw.Int("SELECT count(*) FROM result"), 1);
}

TEST_P(QueueTest, WriteBackAndClaimNextTakesBackAnotherExpiredClaim) {
  // Another worker's lease ran out and nothing else is queued: the step expires that claim and
  // takes it (attempt 2), as ClaimNext would.
  const StudyRecord study = MakeStudy();
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5}), study.space.MakeVector({0.25, 0.75})},
          {});
  std::optional<Claim> held = ClaimNext(db_, Request());
  const Claim mine = *held;
  const auto stale = ClaimNext(db_, Request(0.05));
  ASSERT_TRUE(stale);
  std::this_thread::sleep_for(std::chrono::milliseconds(120));
  const WriteBackAndClaim step =
      WriteBackAndClaimNext(db_, mine, TypedResult(2.5), TestProvenance(), Request(), Always, held);
  EXPECT_EQ(step.status, WriteBackStatus::kApplied);
  ASSERT_TRUE(step.next);
  EXPECT_EQ(step.next->evaluation_id, stale->evaluation_id);
  EXPECT_EQ(step.next->attempt, 2);
  RawDb raw(path_);
  EXPECT_EQ(raw.Column("SELECT coalesce(outcome, 'open') FROM evaluation_attempt ORDER BY "
                       "evaluation_id, attempt"),
            "done\nlease-expired\nopen\n");
}

TEST_P(QueueTest, ClaimBatchTakesSeveralInClaimOrderUnderOneToken) {
  const StudyRecord study = MakeStudy();
  const DesignSpace& space = study.space;
  Enqueue(db_, study,
          {space.MakeVector({0.1, 0.0}), space.MakeVector({0.2, 0.0}), space.MakeVector({0.3, 0.0}),
           space.MakeVector({0.4, 0.0})},
          {});
  EnqueueOptions high;
  high.priority = 5;
  const auto urgent = Enqueue(db_, study, {space.MakeVector({0.9, 0.0})}, high);
  const std::vector<Claim> batch = ClaimBatch(db_, Request(0.5), 3);
  ASSERT_EQ(batch.size(), 3U);
  EXPECT_EQ(batch[0].evaluation_id, urgent[0].evaluation_id);
  EXPECT_EQ(batch[0].x[0], 0.9);
  EXPECT_EQ(batch[1].x[0], 0.1);
  EXPECT_EQ(batch[2].x[0], 0.2);
  for (const Claim& c : batch) {
    EXPECT_EQ(c.attempt, 1);
    EXPECT_EQ(c.claim_token, batch[0].claim_token);
    EXPECT_FALSE(c.cached_result_id);
  }
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM evaluation WHERE status = 1"), 3);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM evaluation_attempt WHERE outcome IS NULL"), 3);
  // One renewal, for the claim being evaluated, renews the whole batch: none expires.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(RenewClaim(db_, batch[2], 60.0), LeaseRenewal::kRenewed);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(ExpireLeases(db_), 0);
  // The rest of the queue, fewer than asked.
  EXPECT_EQ(ClaimBatch(db_, Request(), 3).size(), 2U);
  EXPECT_TRUE(ClaimBatch(db_, Request(), 3).empty());
}

TEST_P(QueueTest, WriteBackBatchSettlesEachClaimAndClaimsTheNextBatchInOneStep) {
  const StudyRecord study = MakeStudy();
  const DesignSpace& space = study.space;
  Enqueue(db_, study,
          {space.MakeVector({0.1, 0.0}), space.MakeVector({0.2, 0.0}), space.MakeVector({0.3, 0.0}),
           space.MakeVector({0.4, 0.0}), space.MakeVector({0.5, 0.0})},
          {});
  std::vector<Claim> held = ClaimBatch(db_, Request(), 4);
  ASSERT_EQ(held.size(), 4U);
  const std::vector<Claim> batch = held;
  // The fourth was cancelled while the batch waited: its write-back changes nothing.
  RawDb raw(path_);
  raw.Exec("UPDATE evaluation SET status = 4 WHERE evaluation_id = " +
           std::to_string(batch[3].evaluation_id));
  std::vector<FinishedClaim> finished(4);
  for (int i = 0; i < 4; ++i) finished[static_cast<std::size_t>(i)].claim = batch[i];
  finished[0].result = TypedResult(0.5);
  finished[0].provenance = TestProvenance();
  finished[1].kind = FinishedClaim::Kind::kRelease;
  finished[1].reason = "stopping";
  finished[2].kind = FinishedClaim::Kind::kError;
  finished[2].reason = "evaluator error: boom";
  finished[3].result = OkResult(1.5, -0.2);  // an untyped output: the general write-back
  finished[3].provenance = TestProvenance();
  const BatchStep step = WriteBackBatchAndClaim(db_, finished, Request(), 2, held);
  EXPECT_EQ(step.statuses, (std::vector<WriteBackStatus>{
                               WriteBackStatus::kApplied, WriteBackStatus::kApplied,
                               WriteBackStatus::kApplied, WriteBackStatus::kAlreadyFinished}));
  // The next batch: the released and the failed attempt's evaluation (back in the queue, oldest
  // first), not the fifth; none of those written back.
  ASSERT_EQ(step.next.size(), 2U);
  EXPECT_EQ(step.next[0].evaluation_id, batch[1].evaluation_id);
  EXPECT_EQ(step.next[1].evaluation_id, batch[2].evaluation_id);
  EXPECT_EQ(step.next[0].x[0], 0.2);
  ASSERT_EQ(held.size(), 2U);
  EXPECT_EQ(held[0].evaluation_id, step.next[0].evaluation_id);
  EXPECT_EQ(raw.Column("SELECT status FROM evaluation ORDER BY evaluation_id"), "2\n1\n1\n4\n0\n");
  EXPECT_EQ(raw.Real("SELECT f FROM result"), 0.5);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM result"), 1);
  EXPECT_EQ(raw.Column("SELECT coalesce(outcome, 'open') FROM evaluation_attempt ORDER BY "
                       "evaluation_id, attempt"),
            "done\nreleased\nopen\nerror\nopen\nsuperseded\n");
  // The released claim's attempt did not count: the cap moved up by one.
  EXPECT_EQ(raw.Int("SELECT max_attempts - attempts FROM evaluation WHERE evaluation_id = " +
                    std::to_string(batch[1].evaluation_id)),
            raw.Int("SELECT max_attempts - attempts FROM evaluation WHERE evaluation_id = " +
                    std::to_string(batch[2].evaluation_id)) +
                1);
  // Without a next batch: the step only settles.
  std::vector<FinishedClaim> last(2);
  for (int i = 0; i < 2; ++i) {
    last[static_cast<std::size_t>(i)].claim = step.next[static_cast<std::size_t>(i)];
    last[static_cast<std::size_t>(i)].result = TypedResult(1.0 + i);
    last[static_cast<std::size_t>(i)].provenance = TestProvenance();
  }
  const BatchStep end = WriteBackBatchAndClaim(db_, last, Request(), 0, held);
  EXPECT_TRUE(end.next.empty());
  EXPECT_TRUE(held.empty());
  EXPECT_EQ(raw.Column("SELECT status FROM evaluation ORDER BY evaluation_id"), "2\n2\n2\n4\n0\n");
}

TEST_P(QueueTest, TypedWriteBackOfAPointDoneMeanwhileLinksTheFirstResult) {
  // Two studies queue the same point; both are claimed before either finishes. The second
  // write-back finds the first's ok result and links it (cached) instead of a second ok row.
  const StudyRecord a = MakeStudy("a");
  const StudyRecord b = MakeStudy("b");
  const DesignVector x = a.space.MakeVector({0.25, 0.75});
  Enqueue(db_, a, {x}, {});
  Enqueue(db_, b, {x}, {});
  const auto claim_a = ClaimNext(db_, Request());
  const auto claim_b = ClaimNext(db_, Request());
  ASSERT_TRUE(claim_a && claim_b);
  EXPECT_EQ(WriteBack(db_, *claim_a, TypedResult(0.5), TestProvenance()),
            WriteBackStatus::kApplied);
  EXPECT_EQ(WriteBack(db_, *claim_b, TypedResult(0.5), TestProvenance()),
            WriteBackStatus::kApplied);
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM result"), 1);
  EXPECT_EQ(raw.Column("SELECT cached FROM evaluation ORDER BY evaluation_id"), "0\n1\n");
  EXPECT_EQ(raw.Int("SELECT count(DISTINCT result_id) FROM evaluation"), 1);
}

TEST_P(QueueTest, SecondWriteBackForAFinishedEvaluationChangesNothing) {
  const StudyRecord study = MakeStudy();
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5})}, {});
  const auto claim = ClaimNext(db_, Request());
  ASSERT_TRUE(claim);
  ASSERT_EQ(WriteBack(db_, *claim, OkResult(1.0, 0.0), TestProvenance()),
            WriteBackStatus::kApplied);
  EXPECT_EQ(WriteBack(db_, *claim, OkResult(2.0, 0.0), TestProvenance()),
            WriteBackStatus::kAlreadyFinished);
  EXPECT_EQ(WriteBack(db_, *claim, EvaluationResult::Failed("late"), TestProvenance()),
            WriteBackStatus::kAlreadyFinished);
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM result"), 1);
  EXPECT_EQ(raw.Real("SELECT f FROM result"), 1.0);
  EXPECT_EQ(raw.Int("SELECT status FROM evaluation"), 2);
}

TEST_P(QueueTest, ExpiredLeaseReturnsEvaluationToQueue) {
  const StudyRecord study = MakeStudy();
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5})}, {});
  const auto claim = ClaimNext(db_, Request(0.05));
  ASSERT_TRUE(claim);
  std::this_thread::sleep_for(std::chrono::milliseconds(120));
  EXPECT_EQ(ExpireLeases(db_), 1);
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT status FROM evaluation"), 0);
  EXPECT_NE(raw.Text("SELECT error FROM evaluation").find("lease expired"), std::string::npos);
  EXPECT_EQ(raw.Text("SELECT outcome FROM evaluation_attempt"), "lease-expired");
  const auto again = ClaimNext(db_, Request());
  ASSERT_TRUE(again);
  EXPECT_EQ(again->attempt, 2);
  EXPECT_NE(again->claim_token, claim->claim_token);
  // The first worker's heartbeat now fails: the claim is no longer its.
  EXPECT_FALSE(RenewLease(db_, *claim, 60.0));
  EXPECT_TRUE(RenewLease(db_, *again, 60.0));
}

TEST_P(QueueTest, RenewalReportsACancelledEvaluation) {
  const StudyRecord study = MakeStudy();
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5}), study.space.MakeVector({0.1, 0.1})}, {});
  const auto cancelled = ClaimNext(db_, Request());
  const auto expired = ClaimNext(db_, Request());
  ASSERT_TRUE(cancelled && expired);
  EXPECT_EQ(RenewClaim(db_, *cancelled, 60.0), LeaseRenewal::kRenewed);
  EXPECT_EQ(CancelEvaluations(db_, study.id, /*include_running=*/true), 2);
  EXPECT_EQ(RenewClaim(db_, *cancelled, 60.0), LeaseRenewal::kCancelled);
  EXPECT_FALSE(RenewLease(db_, *cancelled, 60.0));
  // A claim lost otherwise (expired, taken by another worker) is not a cancellation.
  RawDb raw(path_);
  raw.Exec("UPDATE evaluation SET status = 1, claim_token = 999 WHERE evaluation_id = " +
           std::to_string(expired->evaluation_id));
  EXPECT_EQ(RenewClaim(db_, *expired, 60.0), LeaseRenewal::kLost);
}

TEST_P(QueueTest, LateWriteBackOfAnExpiredClaimStillCompletesOnce) {
  const StudyRecord study = MakeStudy();
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5})}, {});
  const auto slow = ClaimNext(db_, Request(0.05));
  std::this_thread::sleep_for(std::chrono::milliseconds(120));
  const auto fast = ClaimNext(db_, Request());
  ASSERT_TRUE(slow && fast);
  EXPECT_EQ(WriteBack(db_, *slow, OkResult(3.0, 0.0), TestProvenance()), WriteBackStatus::kApplied);
  EXPECT_EQ(WriteBack(db_, *fast, OkResult(3.0, 0.0), TestProvenance()),
            WriteBackStatus::kAlreadyFinished);
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM result"), 1);
  EXPECT_EQ(raw.Text("SELECT group_concat(outcome, ',') FROM (SELECT outcome FROM "
                     "evaluation_attempt ORDER BY attempt) AS a"),
            "lease-expired,superseded");
}

TEST_P(QueueTest, AttemptsAreCappedThenFailedWithTheLastReason) {
  StudyDefinition d = TwoVariableStudy("capped");
  d.max_attempts = 2;
  CreateStudy(db_, d);
  const StudyRecord study = LoadStudy(db_, "capped");
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5})}, {});
  for (int attempt = 1; attempt <= 2; ++attempt) {
    const auto claim = ClaimNext(db_, Request(0.05));
    ASSERT_TRUE(claim) << attempt;
    EXPECT_EQ(claim->attempt, attempt);
    std::this_thread::sleep_for(std::chrono::milliseconds(120));
    ExpireLeases(db_);
  }
  EXPECT_FALSE(ClaimNext(db_, Request()));
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT status FROM evaluation"), 3);
  EXPECT_NE(raw.Text("SELECT error FROM evaluation").find("attempt 2 of 2"), std::string::npos);
}

TEST_P(QueueTest, EvaluatorErrorRequeuesUntilTheCap) {
  const StudyRecord study = MakeStudy();
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5})}, {});
  for (int attempt = 1; attempt <= 3; ++attempt) {
    const auto claim = ClaimNext(db_, Request());
    ASSERT_TRUE(claim);
    RecordAttemptError(db_, *claim, "solver crashed");
  }
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT status FROM evaluation"), 3);
  EXPECT_EQ(raw.Text("SELECT error FROM evaluation"), "solver crashed");
  EXPECT_EQ(raw.Int("SELECT count(*) FROM evaluation_attempt WHERE outcome = 'error'"), 3);
}

TEST_P(QueueTest, FailedOutcomeIsRecordedWithItsReasonAndNotRetried) {
  const StudyRecord study = MakeStudy();
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5})}, {});
  const auto claim = ClaimNext(db_, Request());
  WriteBack(db_, *claim, EvaluationResult::Failed("trim did not converge"), TestProvenance());
  EXPECT_FALSE(ClaimNext(db_, Request()));
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT status FROM evaluation"), 3);
  EXPECT_EQ(raw.Text("SELECT reason FROM result"), "trim did not converge");
  EXPECT_EQ(raw.Text("SELECT error FROM v_evaluations_demo"), "trim did not converge");
}

TEST_P(QueueTest, ReleaseReturnsTheEvaluationWithoutSpendingAnAttempt) {
  StudyDefinition d = TwoVariableStudy("released");
  d.max_attempts = 1;
  CreateStudy(db_, d);
  const StudyRecord study = LoadStudy(db_, "released");
  Enqueue(db_, study, {study.space.MakeVector({0.5, 0.5})}, {});
  const auto claim = ClaimNext(db_, Request());
  Release(db_, *claim, "shutting down");
  const auto again = ClaimNext(db_, Request());
  ASSERT_TRUE(again);
  RecordAttemptError(db_, *again, "boom");  // the one real attempt: now failed
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT status FROM evaluation"), 3);
  EXPECT_EQ(raw.Text("SELECT outcome FROM evaluation_attempt WHERE attempt = 1"), "released");
}

TEST_P(QueueTest, EnqueueIsIdempotentAndReusesEvaluatedIdentities) {
  const StudyRecord a = MakeStudy("a");
  const StudyRecord b = MakeStudy("b");
  const DesignVector x = a.space.MakeVector({0.25, 0.75});
  const auto first = Enqueue(db_, a, {x}, {});
  const auto repeat = Enqueue(db_, a, {x}, {});
  EXPECT_TRUE(first[0].created);
  EXPECT_FALSE(repeat[0].created);
  EXPECT_EQ(first[0].evaluation_id, repeat[0].evaluation_id);
  const auto claim = ClaimNext(db_, Request());
  WriteBack(db_, *claim, OkResult(0.5, 0.1), TestProvenance());
  // Study b has the same evaluator identity: the point is already evaluated.
  const auto cached = Enqueue(db_, b, {x}, {});
  EXPECT_TRUE(cached[0].created);
  EXPECT_TRUE(cached[0].cached);
  EXPECT_EQ(cached[0].status, EvalStatus::kDone);
  EXPECT_FALSE(ClaimNext(db_, Request()));
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM result"), 1);
  EXPECT_EQ(raw.Real("SELECT f FROM v_evaluations_b"), 0.5);
  EXPECT_EQ(raw.Int("SELECT feasible FROM v_evaluations_b"), 0);  // g = 0.1 > 0
}

TEST_P(QueueTest, QuantizedIdentityTreatsRoundingNoiseAsTheSamePoint) {
  const StudyRecord study = MakeStudy();
  const auto first = Enqueue(db_, study, {study.space.MakeVector({0.1 + 0.2, 0.5})}, {});
  const auto second = Enqueue(db_, study, {study.space.MakeVector({0.3, 0.5})}, {});
  EXPECT_EQ(first[0].point_id, second[0].point_id);
  const auto other = Enqueue(db_, study, {study.space.MakeVector({0.3000001, 0.5})}, {});
  EXPECT_NE(first[0].point_id, other[0].point_id);
}

TEST_P(QueueTest, ClaimOfAPointEvaluatedMeanwhileReusesTheResult) {
  const StudyRecord a = MakeStudy("a");
  const StudyRecord b = MakeStudy("b");
  const DesignVector x = a.space.MakeVector({0.25, 0.75});
  Enqueue(db_, a, {x}, {});
  Enqueue(db_, b, {x}, {});  // both queued: b cannot reuse anything yet
  const auto claim_a = ClaimNext(db_, Request());
  WriteBack(db_, *claim_a, OkResult(0.5, 0.1), TestProvenance());
  const auto claim_b = ClaimNext(db_, Request());
  ASSERT_TRUE(claim_b);
  ASSERT_TRUE(claim_b->cached_result_id);
  EXPECT_EQ(WriteBackCached(db_, *claim_b), WriteBackStatus::kApplied);
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM result"), 1);
  EXPECT_EQ(raw.Int("SELECT sum(cached) FROM evaluation"), 1);
}

TEST_P(QueueTest, StudyScopedClaimsIgnoreOtherStudies) {
  const StudyRecord a = MakeStudy("a");
  const StudyRecord b = MakeStudy("b");
  Enqueue(db_, a, {a.space.MakeVector({0.1, 0.1})}, {});
  Enqueue(db_, b, {b.space.MakeVector({0.2, 0.2})}, {});
  ClaimRequest only_b = Request();
  only_b.study_id = b.id;
  const auto claim = ClaimNext(db_, only_b);
  ASSERT_TRUE(claim);
  EXPECT_EQ(claim->study_id, b.id);
  EXPECT_FALSE(ClaimNext(db_, only_b));
}

TEST_P(QueueTest, CancelAndRetry) {
  const StudyRecord study = MakeStudy();
  Enqueue(db_, study, {study.space.MakeVector({0.1, 0.1}), study.space.MakeVector({0.2, 0.2})}, {});
  const auto running = ClaimNext(db_, Request());
  EXPECT_EQ(CancelEvaluations(db_, study.id, false), 1);
  EXPECT_EQ(WriteBack(db_, *running, OkResult(1, 0), TestProvenance()), WriteBackStatus::kApplied);
  EXPECT_EQ(RetryEvaluations(db_, study.id), 1);
  const auto again = ClaimNext(db_, Request());
  ASSERT_TRUE(again);
  EXPECT_EQ(again->attempt, 1);
  RawDb raw(path_);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM evaluation WHERE status = 1"), 1);
  EXPECT_EQ(raw.Int("SELECT count(*) FROM evaluation WHERE status = 2"), 1);
}

TEST_P(QueueTest, RecordsSamplesWithTheirPoints) {
  const StudyRecord study = MakeStudy();
  NewSample sample;
  sample.generator = store::SampleKind::kOlhEse;
  sample.seed = 0xfedcba9876543210ULL;  // above 2^63: stored as its bit pattern
  sample.points = {study.space.MakeVector({0.1, 0.1}), study.space.MakeVector({0.9, -0.9})};
  const auto [record, outcomes] = RecordSampleAndEnqueue(db_, study, 0, sample, 0);
  EXPECT_EQ(outcomes.size(), 2u);
  EXPECT_THROW(RecordSampleAndEnqueue(db_, study, 0, sample, 0), InputError);
  const auto samples = ListSamples(db_, study.id);
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0].seed, 0xfedcba9876543210ULL);
  const auto points = SampledPoints(db_, study.id);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1][1], -0.9);
  EXPECT_EQ(NextSampleOrdinal(db_, study.id), 1);
}

}  // namespace rotorstudy::store
