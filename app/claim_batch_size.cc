// The claim batch's size; see claim_batch_size.h.
#include "app/claim_batch_size.h"

#include <algorithm>
#include <cmath>

namespace rotorstudy::app {

int NextClaimBatchSize(int previous, double mean_evaluation_s, double lease_s) {
  const int ceiling = std::clamp(2 * previous, 1, kMaxClaimBatch);
  if (mean_evaluation_s < 0.0) return std::clamp(previous, 1, kMaxClaimBatch);  // nothing timed
  const double target_s = std::min(kClaimBatchSeconds, lease_s / 10.0);
  if (mean_evaluation_s <= 0.0) return ceiling;
  const double fits = std::floor(target_s / mean_evaluation_s);
  return fits >= ceiling ? ceiling : std::max(1, static_cast<int>(fits));
}

}  // namespace rotorstudy::app
