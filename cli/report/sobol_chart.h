// Sobol' indices of one sensitivity run as a bar chart for `report` (issue 21): per input, the
// first-order index S_i and the total index T_i side by side with their bootstrap intervals as
// whiskers; the elimination threshold, when the run had one, as a dashed line.
#pragma once

#include <string>

#include "app/report_service.h"

namespace rotorstudy::cli {

std::string RenderSobolSvg(const store::SensitivityRunRecord& run);

}  // namespace rotorstudy::cli
