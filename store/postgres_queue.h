// The queue's two hot operations on PostgreSQL, each one statement (store/queue.cc calls them for
// a PostgreSQL connection; SQLite keeps its statement-by-statement transactions). One statement is
// atomic by itself (store/database.h), so each keeps the promises of queue.h with one round trip
// instead of 6–8: data-modifying WITH clauses do the steps that the SQLite path does statement by
// statement, under the same row locks. Alone each is its own commit; a worker's batch step
// (WriteBackBatchAndClaim) runs several inside one transaction, so one commit.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "store/queue.h"

namespace rotorstudy::store {

// ClaimBatch's expiry of stale leases, claim of the best `count` queued rows (FOR UPDATE SKIP
// LOCKED), attempt records, points and identity-cache look-ups in one statement; in claim order.
// Rows whose lease the same statement expires are claimable by its second run, which follows when
// nothing else was queued. In autocommit, or inside the caller's transaction.
std::vector<Claim> PostgresClaimBatch(Connection& connection, const ClaimRequest& request,
                                      int count, std::int64_t claim_token);

// WriteBack's common case in one statement: the evaluation still open (locked FOR UPDATE), its
// result inserted, the evaluation finished and the attempt closed. Returns false, having changed
// nothing, when that is not the whole story (the evaluation is finished, an ok result of the point
// exists or is committed concurrently, or an output has no typed column of `columns`): the caller
// then runs the general write-back transaction.
bool PostgresWriteBackInOneStatement(Connection& connection, const Claim& claim,
                                     const EvaluationResult& result, const Provenance& provenance,
                                     const std::set<std::string>& columns);

}  // namespace rotorstudy::store
