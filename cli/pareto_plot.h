// The Pareto front of a study's feasible evaluations as a plot of its first two objectives:
// every feasible design, the front as a staircase closed at the reference point (the region it
// bounds is what the hypervolume measures), the reference point; axes with units. Used by
// `pareto --plot` and `report`.
#pragma once

#include "app/pareto_service.h"
#include "cli/svg_plot.h"

namespace rotorstudy::cli {

LinePlot ParetoFrontPlot(const app::ParetoOutcome& outcome);

}  // namespace rotorstudy::cli
