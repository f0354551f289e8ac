// The evaluation queue protocol (ARCHITECTURE.md §3): atomic claims with leases (SQLite: under
// BEGIN IMMEDIATE; PostgreSQL: row locks, FOR UPDATE SKIP LOCKED), heartbeats, expiry back to the
// queue with capped attempts, and a write-back of result and status in one transaction that is a
// no-op for a finished evaluation. A worker claims and writes back in batches (ClaimBatch,
// WriteBackBatchAndClaim) so that fast evaluations share one commit; every promise below holds
// for each claim of a batch as for a single claim.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/condition.h"
#include "engine/core/design_space.h"
#include "engine/core/evaluation.h"
#include "store/sqlite.h"
#include "store/study_store.h"

namespace rotorstudy::store {

struct ClaimRequest {
  std::optional<std::int64_t> study_id;  // only this study's evaluations, or any
  std::string worker;                    // e.g. "w3-12345" (claimer name and pid)
  std::string host;
  double lease_s = 60.0;
};

// A claimed evaluation: what the worker needs to run it and to write it back.
struct Claim {
  std::int64_t evaluation_id = 0;
  std::int64_t study_id = 0;
  std::int64_t point_id = 0;
  std::int64_t condition_id = 0;
  int attempt = 0;
  std::int64_t claim_token = 0;
  std::string worker;
  std::string host;
  DesignVector x;
  // An ok result of the same identity that appeared after enqueueing (another study's): the
  // worker links it instead of evaluating.
  std::optional<std::int64_t> cached_result_id;
};

// Returns expired leases to the queue, or fails them when attempts reached max_attempts.
// Every claim and every CLI command that reads the queue calls it. Returns rows touched.
int ExpireLeases(Connection& connection);

// Claims the highest-priority, oldest queued evaluation, or nullopt when none is queued.
std::optional<Claim> ClaimNext(Connection& connection, const ClaimRequest& request);

// Claims up to `count` (>= 1) queued evaluations at once, highest priority and oldest first, in
// one transaction and one commit. Each is claimed as ClaimNext claims one: status running, its own
// attempt (counted against max_attempts), a lease of request.lease_s; they share one claim token,
// so that one RenewClaim renews the lease of every claim of the batch still running. A batch is a
// set of independent claims: each is written back, released or expires on its own. Empty when
// none is queued.
std::vector<Claim> ClaimBatch(Connection& connection, const ClaimRequest& request, int count);

// Renews the lease; false when the claim is no longer ours (expired and taken, or finished).
bool RenewLease(Connection& connection, const Claim& claim, double lease_s);

enum class LeaseRenewal { kRenewed, kLost, kCancelled };
// RenewLease that says why not: kCancelled when the evaluation was cancelled (`cancel
// --running`), so that the worker stops the program; kLost when it is no longer ours otherwise.
// Renews, in the same statement, the lease of every other claim of the same batch (ClaimBatch: the
// same claim token) that is still running.
LeaseRenewal RenewClaim(Connection& connection, const Claim& claim, double lease_s);

struct Provenance {
  std::string evaluator_identity;
  std::string fidelity;
  double wall_time_s = 0.0;
};

enum class WriteBackStatus { kApplied, kAlreadyFinished };

// Writes the result and the evaluation's final status in one transaction. Accepted while the
// evaluation is queued or running (by anyone: a slow worker whose lease expired still completes
// it); for a finished evaluation it changes nothing and returns kAlreadyFinished.
WriteBackStatus WriteBack(Connection& connection, const Claim& claim,
                          const EvaluationResult& result, const Provenance& provenance);

struct WriteBackAndClaim {
  WriteBackStatus status = WriteBackStatus::kApplied;
  bool claim_tried = false;   // want_next() held, so a claim was attempted
  std::optional<Claim> next;  // its claim, or nullopt (none queued, or not tried)
};
// A worker's step from one evaluation to the next: WriteBack, then ClaimNext when `want_next()`
// is true (asked first), with the promises of the two calls, in one transaction and one commit:
// WriteBackBatchAndClaim with one finished claim and a next batch of one. `held` is the caller's
// record of the claim to give back if the call ends in an exception: it is cleared once the
// write-back has committed and holds the next claim once that is taken.
WriteBackAndClaim WriteBackAndClaimNext(Connection& connection, const Claim& claim,
                                        const EvaluationResult& result,
                                        const Provenance& provenance, const ClaimRequest& request,
                                        const std::function<bool()>& want_next,
                                        std::optional<Claim>& held);

// What a worker did with one claim of its batch, for WriteBackBatchAndClaim.
struct FinishedClaim {
  enum class Kind {
    kResult,   // evaluated: WriteBack(claim, result, provenance)
    kCached,   // WriteBackCached(claim)
    kRelease,  // not run: Release(claim, reason)
    kError,    // RecordAttemptError(claim, reason)
  };
  Kind kind = Kind::kResult;
  Claim claim;
  EvaluationResult result;
  Provenance provenance;
  std::string reason;
};

struct BatchStep {
  // Per finished claim, in order: kAlreadyFinished where a write-back (kResult, kCached) found
  // the evaluation finished; kApplied otherwise.
  std::vector<WriteBackStatus> statuses;
  std::vector<Claim> next;  // ClaimBatch(next_count), or empty (none queued, or next_count 0)
};
// A worker's step from one batch of claims to the next, with one commit (one WAL flush on
// PostgreSQL, one write transaction on SQLite) for all of it: for each finished claim, in order,
// what WriteBack, WriteBackCached, Release or RecordAttemptError does, then, when next_count > 0,
// ClaimBatch(request, next_count); all in one transaction, so all of it takes effect or none
// (then the claims' leases expire as a dead worker's would). Each write-back keeps WriteBack's
// promise: it is applied only while its evaluation is open and never changes a finished one, so
// an evaluation ends done once, whoever writes it back. The claims leave the evaluations written
// back in the same step alone. `held` is the caller's record of the claims to give back if the
// call ends in an exception: it holds the finished claims until the commit and the next batch
// once that is taken.
BatchStep WriteBackBatchAndClaim(Connection& connection, const std::vector<FinishedClaim>& finished,
                                 const ClaimRequest& request, int next_count,
                                 std::vector<Claim>& held);

// Links an existing ok result (Claim::cached_result_id) as the evaluation's result.
WriteBackStatus WriteBackCached(Connection& connection, const Claim& claim);

// Gives the evaluation back to the queue without counting the attempt (worker shutting down).
void Release(Connection& connection, const Claim& claim, const std::string& reason);

// Release() for a worker whose write just failed with StorageFullError: tries it, and once more
// after a passive checkpoint (which, when every frame gets copied, lets the next write reuse the
// start of the -wal file rather than grow it). False when the claim could not be given back; its
// lease then expires and the next claim or command requeues it.
bool ReleaseAfterStorageFull(Connection& connection, const Claim& claim, const std::string& reason);

// The attempt ended in an unexpected error (not an outcome): requeue, or fail at the cap.
void RecordAttemptError(Connection& connection, const Claim& claim, const std::string& reason);

// Cancels queued (and, with include_running, running) evaluations of a study; returns count.
int CancelEvaluations(Connection& connection, std::int64_t study_id, bool include_running);

// Returns failed and cancelled evaluations of a study to the queue with a fresh attempt budget.
int RetryEvaluations(Connection& connection, std::int64_t study_id);

}  // namespace rotorstudy::store
