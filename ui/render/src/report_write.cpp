// Composing and writing one report by extension.
#include <algorithm>
#include <cctype>

#include "imuwb/render/report.hpp"

namespace imuwb::render {

bool format_from_path(const std::filesystem::path& path, ReportFormat& out) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".pdf") {
        out = ReportFormat::Pdf;
        return true;
    }
    if (ext == ".html" || ext == ".htm") {
        out = ReportFormat::Html;
        return true;
    }
    return false;
}

RenderResult write_document(const Document& doc, const std::filesystem::path& out,
                            const ProgressFn& progress) {
    ReportFormat f{};
    if (!format_from_path(out, f)) {
        RenderResult r;
        r.status = Status::Error;
        r.message = out.string() + ": the report must end in .pdf or .html";
        return r;
    }
    const QString path = QString::fromStdString(out.string());
    return f == ReportFormat::Pdf ? write_pdf(doc, path, progress)
                                  : write_html(doc, path, progress);
}

RenderResult write_report(const session::Session& session, const pipeline::AnalysisReport& report,
                          const std::filesystem::path& out, const ReportOptions& options,
                          const ProgressFn& progress) {
    ReportFormat f{};
    if (report.status != Status::Ok) {
        // The file name's error first, as before; then the analysis'.
        if (!format_from_path(out, f)) return write_document({}, out, progress);
        RenderResult r;
        r.status = Status::Error;
        r.message = report.source + ": the analysis failed: " + report.message;
        return r;
    }
    return write_document(compose_report(session, report, options), out, progress);
}

}  // namespace imuwb::render
