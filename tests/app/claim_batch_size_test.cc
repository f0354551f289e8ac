// The claim batch's size (app/claim_batch_size.h): a trivial evaluator reaches kMaxClaimBatch by
// doubling from one, a slow one stays at one, and a batch aims at kClaimBatchSeconds of work.
#include "app/claim_batch_size.h"

#include <gtest/gtest.h>

#include <vector>

namespace rotorstudy::app {
namespace {

TEST(ClaimBatchSize, TrivialEvaluationsDoubleUpToTheCap) {
  int size = 1;
  std::vector<int> sizes;
  for (int i = 0; i < 8; ++i) sizes.push_back(size = NextClaimBatchSize(size, 1e-6, 60.0));
  EXPECT_EQ(sizes, (std::vector<int>{2, 4, 8, 16, 32, 64, 64, 64}));
  EXPECT_EQ(NextClaimBatchSize(64, 0.0, 60.0), kMaxClaimBatch);
}

TEST(ClaimBatchSize, SlowEvaluationsTakeOneAtATime) {
  EXPECT_EQ(NextClaimBatchSize(1, 5.0, 60.0), 1);   // a 5 s rotor evaluation
  EXPECT_EQ(NextClaimBatchSize(8, 0.06, 60.0), 1);  // longer than the batch's target
  EXPECT_EQ(NextClaimBatchSize(64, 0.05, 60.0), 1);
}

TEST(ClaimBatchSize, ABatchAimsAtItsTargetTime) {
  // 50 ms / 5 ms = 10 evaluations, also when the previous batch was larger.
  EXPECT_EQ(NextClaimBatchSize(64, 0.005, 60.0), 10);
  EXPECT_EQ(NextClaimBatchSize(4, 0.005, 60.0), 8);  // at most doubling
  // A 1 s lease: a batch takes at most a tenth of it (0.1 s > 50 ms: the target rules).
  EXPECT_EQ(NextClaimBatchSize(64, 0.005, 1.0), 10);
  // A lease of 0.2 s (below the worker's minimum, for the rule): 20 ms / 5 ms.
  EXPECT_EQ(NextClaimBatchSize(64, 0.005, 0.2), 4);
}

TEST(ClaimBatchSize, NothingTimedKeepsTheSize) {
  EXPECT_EQ(NextClaimBatchSize(16, -1.0, 60.0), 16);
  EXPECT_EQ(NextClaimBatchSize(0, -1.0, 60.0), 1);
}

}  // namespace
}  // namespace rotorstudy::app
