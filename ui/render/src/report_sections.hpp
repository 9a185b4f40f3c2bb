#pragma once
// The plot sections of the report (report_plots.cpp), used by compose_report.
#include "imuwb/pipeline/analyze.hpp"
#include "imuwb/render/document.hpp"
#include "imuwb/render/report.hpp"
#include "imuwb/session/session.hpp"

namespace imuwb::render::detail {

void magnitude_plots(Document& d, const session::Session& s, const pipeline::AnalysisReport& r,
                     const ReportOptions& o);
void series_section(Document& d, const session::Session& s, const pipeline::AnalysisReport& r,
                    const ReportOptions& o);
void allan_section(Document& d, const pipeline::AnalysisReport& r);

}  // namespace imuwb::render::detail
