#pragma once
// A simple document model (headings, paragraphs, tables, rows of plots) and its two renderings:
// a paginated vector PDF (QPdfWriter) and a self-contained HTML file (plots as inline SVG, no
// external references). The report composer (report.hpp) builds one; anything else may too.
#include <string>
#include <vector>

#include <QString>
#include <QStringList>

#include "imuwb/common/progress.hpp"
#include "imuwb/render/plot.hpp"

namespace imuwb::render {

struct Table {
    QStringList header;
    std::vector<QStringList> rows;
    // Columns whose cells are left-aligned (the others are right-aligned numbers).
    std::vector<int> left_columns = {0};
};

struct Block {
    enum class Kind { Heading, Subheading, Paragraph, Table, Plots };
    Kind kind = Kind::Paragraph;
    QString text;             // Heading, Subheading, Paragraph (and the caption of Table/Plots)
    Table table;              // Table
    std::vector<Plot> plots;  // Plots: drawn side by side, one row
    double height_mm = 60;    // Plots: row height on the PDF page
};

struct Document {
    QString title;
    QString subtitle;
    std::vector<Block> blocks;

    void heading(const QString& t) { blocks.push_back({Block::Kind::Heading, t, {}, {}, 0}); }
    void subheading(const QString& t) { blocks.push_back({Block::Kind::Subheading, t, {}, {}, 0}); }
    void paragraph(const QString& t) { blocks.push_back({Block::Kind::Paragraph, t, {}, {}, 0}); }
    void table(Table t, const QString& caption = {}) {
        blocks.push_back({Block::Kind::Table, caption, std::move(t), {}, 0});
    }
    void plots(std::vector<Plot> p, double height_mm = 60, const QString& caption = {}) {
        blocks.push_back({Block::Kind::Plots, caption, {}, std::move(p), height_mm});
    }
};

struct RenderResult {
    Status status = Status::Ok;
    std::string message;  // names the file and the problem when status != Ok
    int pages = 0;        // PDF only
};

// A4 portrait, vector. Needs a QGuiApplication (any platform, e.g. offscreen). `progress` is
// called per block; returning false stops with Status::Cancelled and removes the partial file.
RenderResult write_pdf(const Document& doc, const QString& path, const ProgressFn& progress = {});
// One file: inline CSS, plots as inline SVG. Needs a QGuiApplication.
RenderResult write_html(const Document& doc, const QString& path, const ProgressFn& progress = {});
// The HTML text itself.
QString to_html(const Document& doc, const ProgressFn& progress = {}, bool* cancelled = nullptr);

}  // namespace imuwb::render
