#pragma once
// The lab report of one session: metadata and data quality, time series and histograms with the
// statistics, tilt and field magnitude, Allan deviation plots with error bars and the fitted
// asymptotes, the noise-parameter table, the datasheet comparison and a generated plain-language
// reading. Every number is taken from a pipeline::AnalysisReport (as `imuwb analyze` computes it)
// and printed with format_number, the same way `imuwb report` tests read them back.
#include <filesystem>
#include <string>
#include <vector>

#include <QString>
#include <QStringList>

#include "imuwb/common/progress.hpp"
#include "imuwb/pipeline/analyze.hpp"
#include "imuwb/render/document.hpp"
#include "imuwb/session/session.hpp"

namespace imuwb::render {

struct ReportOptions {
    std::size_t time_series_buckets = 600;  // min/max buckets per time-series plot
    bool time_series = true;
    bool histograms = true;
    QString title;  // empty: "IMU characterisation: <file name>"
};

// %.*g with `digits` significant digits ("-" for NaN or inf). The report prints statistics with
// 6 digits, noise parameters and ratios with 4, uncertainties with 2.
QString format_number(double v, int digits);

// The generated reading of the results, one sentence per item, e.g. "gyro angle random walk N
// is 2.4x the datasheet figure (outside); bias instability is within spec".
QStringList plain_language_reading(const pipeline::AnalysisReport& report);

// The whole report as a document.
Document compose_report(const session::Session& session, const pipeline::AnalysisReport& report,
                        const ReportOptions& options = {});

enum class ReportFormat { Pdf, Html };
// By extension (.pdf, .html/.htm); false when it is neither.
bool format_from_path(const std::filesystem::path& path, ReportFormat& out);

// Any document as PDF or HTML by the extension of `out` (Status::Error naming the file when it
// is neither).
RenderResult write_document(const Document& doc, const std::filesystem::path& out,
                            const ProgressFn& progress = {});

// Composes and writes the report; the format comes from the extension.
RenderResult write_report(const session::Session& session, const pipeline::AnalysisReport& report,
                          const std::filesystem::path& out, const ReportOptions& options = {},
                          const ProgressFn& progress = {});

// A batch of sessions: one row per file.
struct SummaryRow {
    std::string file;
    std::string report;  // the report written for it (empty when it failed)
    std::string error;   // why it failed (empty when it did not)
    pipeline::AnalysisReport analysis;
};

// The comparison table of a batch (file, samples, duration, rate, per-sensor N / sigma_min / K
// as the largest of the three axes, datasheet verdicts).
Table summary_table(const std::vector<SummaryRow>& rows);
Document compose_summary(const std::vector<SummaryRow>& rows);
// The same table as CSV (header row first).
std::string summary_csv(const std::vector<SummaryRow>& rows);

}  // namespace imuwb::render
