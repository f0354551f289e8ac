// How many evaluations a claimer takes per claim (store::ClaimBatch): as many as it runs in about
// kClaimBatchSeconds, so that fast evaluations share one commit (a trivial evaluator takes
// kMaxClaimBatch, a 5 s rotor evaluation one), starting at one and at most doubling per batch.
#pragma once

namespace rotorstudy::app {

inline constexpr int kMaxClaimBatch = 64;
// The evaluation time a batch aims at (s): what a batch delays the first write-back of its
// evaluations, and how long its later claims wait. At most a tenth of the lease.
inline constexpr double kClaimBatchSeconds = 0.05;

// The next batch's size after a batch of `previous` claims whose evaluations took
// `mean_evaluation_s` each (wall clock; negative when none was evaluated): in [1, kMaxClaimBatch],
// at most 2 * previous, about min(kClaimBatchSeconds, lease_s / 10) / mean_evaluation_s.
int NextClaimBatchSize(int previous, double mean_evaluation_s, double lease_s);

}  // namespace rotorstudy::app
