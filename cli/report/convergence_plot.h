// The EGO convergence plot of a study (issue 21): three panels over the number of designs
// evaluated, one series per run: the best feasible value (hypervolume for multi-objective runs),
// each iteration's weight w, and its largest criterion (log scale when positive). `ego status
// --plot` writes it alone; `report` embeds it.
#pragma once

#include <string>

#include "app/ego_convergence.h"

namespace rotorstudy::cli {

// One SVG document; `id` makes its clip paths unique within a page.
std::string RenderConvergenceSvg(const app::EgoConvergence& convergence,
                                 const std::string& id = "convergence");

}  // namespace rotorstudy::cli
