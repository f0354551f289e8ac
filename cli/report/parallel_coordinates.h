// The parallel-coordinates plot of a study's designs for `report` (issue 21): one vertical axis
// per design variable, objective and constraint output (labelled with units, ends with their
// values), one polyline per done or failed evaluation: coloured by the first objective when
// feasible, dashed grey when infeasible, short-dashed red when failed (through the axes it has
// values on: its variables, and none of the missing outputs), each look in the legend; the counts
// under the plot name the cancelled, queued and running evaluations, which are not drawn. Failed
// lines are drawn first and feasible ones last. Each line carries its normalized axis positions
// (data-t, NaN where it has no value) so the
// page's script (kParallelCoordinatesScript) can filter by brushing: drag along an axis to keep
// the lines that pass through the interval, double-click the axis to clear it.
#pragma once

#include <string>

#include "app/report_service.h"

namespace rotorstudy::cli {

// The <svg id="pc"> element (without script), or a sentence when no evaluation is done or failed.
std::string RenderParallelCoordinatesSvg(const app::StudyReport& report);

// The brushing script (plain JavaScript, no library). It updates #pc-count with the number
// of lines selected and marks the others with the class "filtered".
extern const char* const kParallelCoordinatesScript;

}  // namespace rotorstudy::cli
