// `report NAME --html FILE` (issue 21): one self-contained HTML page of a study (inline SVG, a
// short script for brushing, no network). The page is a list of sections, each built by one
// function from app::StudyReport; a section a study lacks says why instead of drawing nothing.
// New data (the carpet noise map, HHC histories) slot in as further sections (kSections in
// html_report.cc).
#pragma once

#include <string>

#include "app/report_service.h"

namespace rotorstudy::cli {

// `generated_at` is printed in the header (e.g. an ISO-8601 UTC time).
std::string RenderReportHtml(const app::StudyReport& report, const std::string& generated_at);

}  // namespace rotorstudy::cli
