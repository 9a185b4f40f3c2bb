// The document as one self-contained HTML file: inline CSS, plots as inline SVG.
#include <algorithm>

#include <QFile>
#include <QSaveFile>

#include "imuwb/render/document.hpp"

namespace imuwb::render {
namespace {

constexpr double kContentWidthPt = 180.0 * 72.0 / 25.4;  // the PDF's text width (A4 - margins)

const char* const kCss =
    "body{font-family:'DejaVu Sans',sans-serif;font-size:10pt;max-width:60em;margin:2em auto;"
    "padding:0 1em;color:#111}h1{font-size:18pt}h2{font-size:14pt;border-bottom:1px solid #ccc;"
    "margin-top:1.6em}h3{font-size:11pt}table{border-collapse:collapse;margin:0.5em 0 1em 0;"
    "font-size:8.5pt}th{background:#e6ebf2;text-align:left}th,td{padding:2px 6px;"
    "border-bottom:1px solid #ddd}td.n{text-align:right;font-variant-numeric:tabular-nums}"
    ".plots{display:flex;gap:0.5em}.plots svg{width:100%;height:auto}.caption{font-style:italic;"
    "color:#444}";

QString esc(const QString& s) {
    return s.toHtmlEscaped();
}

QString inline_svg(const Plot& plot, QSizeF size) {
    QString svg = QString::fromUtf8(plot_svg(plot, size));
    // Drop the XML declaration (and any DOCTYPE): the element sits inside HTML.
    const auto start = svg.indexOf("<svg");
    if (start > 0) svg.remove(0, start);
    return svg;
}

QString table_html(const Table& t) {
    QString h = "<table>\n<tr>";
    for (const auto& c : t.header)
        h += "<th>" + esc(c) + "</th>";
    h += "</tr>\n";
    for (const auto& row : t.rows) {
        h += "<tr>";
        for (qsizetype c = 0; c < row.size(); ++c) {
            const bool left = std::find(t.left_columns.begin(), t.left_columns.end(),
                                        static_cast<int>(c)) != t.left_columns.end();
            h += (left ? "<td>" : "<td class=\"n\">") + esc(row[c]) + "</td>";
        }
        h += "</tr>\n";
    }
    return h + "</table>\n";
}

}  // namespace

QString to_html(const Document& doc, const ProgressFn& progress, bool* cancelled) {
    if (cancelled) *cancelled = false;
    QString h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                esc(doc.title) + "</title>\n<style>" + kCss + "</style>\n</head>\n<body>\n";
    h += "<h1>" + esc(doc.title) + "</h1>\n";
    if (!doc.subtitle.isEmpty()) h += "<p>" + esc(doc.subtitle) + "</p>\n";
    const double n = static_cast<double>(std::max<std::size_t>(doc.blocks.size(), 1));
    for (std::size_t i = 0; i < doc.blocks.size(); ++i) {
        if (!report_progress(progress, static_cast<double>(i) / n)) {
            if (cancelled) *cancelled = true;
            return {};
        }
        const Block& b = doc.blocks[i];
        switch (b.kind) {
            case Block::Kind::Heading:
                h += "<h2>" + esc(b.text) + "</h2>\n";
                break;
            case Block::Kind::Subheading:
                h += "<h3>" + esc(b.text) + "</h3>\n";
                break;
            case Block::Kind::Paragraph:
                h += "<p>" + esc(b.text).replace("\n", "<br>") + "</p>\n";
                break;
            case Block::Kind::Table:
                if (!b.text.isEmpty()) h += "<p class=\"caption\">" + esc(b.text) + "</p>\n";
                h += table_html(b.table);
                break;
            case Block::Kind::Plots: {
                if (!b.text.isEmpty()) h += "<p class=\"caption\">" + esc(b.text) + "</p>\n";
                const double w =
                    kContentWidthPt / static_cast<double>(std::max<std::size_t>(b.plots.size(), 1));
                const QSizeF size(w, b.height_mm * 72.0 / 25.4);
                h += "<div class=\"plots\">\n";
                for (const auto& p : b.plots)
                    h += "<div style=\"flex:1\">" + inline_svg(p, size) + "</div>\n";
                h += "</div>\n";
                break;
            }
        }
    }
    h += "</body>\n</html>\n";
    return h;
}

RenderResult write_html(const Document& doc, const QString& path, const ProgressFn& progress) {
    RenderResult r;
    bool cancelled = false;
    const QString html = to_html(doc, progress, &cancelled);
    if (cancelled) {
        r.status = Status::Cancelled;
        r.message = "cancelled";
        return r;
    }
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly)) {
        r.status = Status::Error;
        r.message = (path + ": cannot be written: " + f.errorString()).toStdString();
        return r;
    }
    f.write(html.toUtf8());
    if (!f.commit()) {
        r.status = Status::Error;
        r.message = (path + ": cannot be written: " + f.errorString()).toStdString();
        return r;
    }
    report_progress(progress, 1.0);
    return r;
}

}  // namespace imuwb::render
