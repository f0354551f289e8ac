// WEIF weight schedules; see weight_schedule.h.
#include "engine/sbo/ego/weight_schedule.h"

#include <fmt/format.h>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"

namespace rotorstudy::sbo {

WeightSchedule WeightSchedule::Constant(double w, int min_iterations) {
  WeightSchedule s;
  s.stages.push_back({w, min_iterations, 0, true});
  return s;
}

WeightSchedule WeightSchedule::UntilNoImprovement(const std::vector<double>& ws) {
  WeightSchedule s;
  for (double w : ws) s.stages.push_back({w, 1, 0, true});
  return s;
}

WeightSchedule WeightSchedule::SeedChapter9() {
  WeightSchedule s;
  s.stages.push_back({0.2, 2, 2, false});
  s.stages.push_back({0.8, 1, 0, true});
  return s;
}

bool WeightSchedule::IsValid(std::string* why) const {
  const OptionCheck check("WeightSchedule", why);
  if (stages.empty()) return check.FailText("stages", "[]", "give at least one stage");
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const WeightStage& s = stages[i];
    const std::string stage = fmt::format("stages[{}].", i);
    if (!(s.w >= 0.0 && s.w <= 1.0)) return check.Fail(stage + "w", s.w, "must be in [0, 1]");
    if (s.min_iterations < 1)
      return check.Fail(stage + "min_iterations", s.min_iterations, "must be >= 1");
    if (s.max_iterations < 0)
      return check.Fail(stage + "max_iterations", s.max_iterations, "must be >= 0");
  }
  return true;
}

WeightDecision NextWeight(const WeightSchedule& schedule, const std::vector<bool>& improved) {
  std::string why;
  if (!schedule.IsValid(&why)) throw InputError(why);
  std::size_t stage = 0;
  int count = 0;
  for (bool imp : improved) {
    if (stage >= schedule.stages.size()) break;
    const WeightStage& s = schedule.stages[stage];
    ++count;
    const bool capped = s.max_iterations > 0 && count >= s.max_iterations;
    const bool stalled = s.until_no_improvement && count >= s.min_iterations && !imp;
    if (capped || stalled) {
      ++stage;
      count = 0;
    }
  }
  WeightDecision d;
  d.exhausted = stage >= schedule.stages.size();
  d.stage = static_cast<int>(stage);
  d.iteration_in_stage = count;
  d.w = d.exhausted ? schedule.stages.back().w : schedule.stages[stage].w;
  return d;
}

}  // namespace rotorstudy::sbo
