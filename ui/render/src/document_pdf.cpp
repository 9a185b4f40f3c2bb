// The document as a paginated A4 vector PDF.
#include <algorithm>
#include <cmath>

#include <QFile>
#include <QFontMetricsF>
#include <QPageLayout>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>

#include "fonts.hpp"
#include "imuwb/render/document.hpp"
#include "table_layout.hpp"

namespace imuwb::render {
namespace {

constexpr int kDpi = 300;
constexpr double kMarginMm = 15.0;

class PdfLayout {
  public:
    PdfLayout(QPdfWriter& writer, QPainter& painter) : writer_(writer), p_(painter) {
        mm_ = kDpi / 25.4;
        left_ = kMarginMm * mm_;
        top_ = kMarginMm * mm_;
        width_ = writer.width() - 2 * left_;
        bottom_ = writer.height() - kMarginMm * mm_;
        y_ = top_;
    }

    int pages() const { return page_; }
    double mm() const { return mm_; }

    void title(const QString& t, const QString& sub) {
        QFont f = font(16, true);
        text_block(t, f, 2);
        if (!sub.isEmpty()) text_block(sub, font(8.5, false), 4);
    }

    void heading(const QString& t, bool sub) {
        const QFont f = font(sub ? 10.0 : 13.0, true);
        const QFontMetricsF fm(f, p_.device());
        // Keep a heading with at least some of what follows.
        need(fm.height() * 1.5 + 25 * mm_);
        y_ += (sub ? 2.0 : 4.0) * mm_;
        text_block(t, f, 1.5);
    }

    void paragraph(const QString& t) { text_block(t, font(8.5, false), 2); }

    void table(const Table& t, const QString& caption) {
        if (!caption.isEmpty()) text_block(caption, font(8, false, true), 1);
        TableLayout lay = layout_table(t, width_, p_.device());
        const double rh = lay.row_height;
        need(2 * rh);
        auto header = [&] {
            draw_table_row(p_, lay, t.header, left_, y_, true, t.left_columns);
            y_ += rh;
        };
        header();
        for (const auto& row : t.rows) {
            if (y_ + rh > bottom_) {
                new_page();
                header();
            }
            draw_table_row(p_, lay, row, left_, y_, false, t.left_columns);
            y_ += rh;
        }
        y_ += 3 * mm_;
    }

    void plots(const std::vector<Plot>& plots, double height_mm, const QString& caption) {
        const double h = height_mm * mm_;
        need(h + 8 * mm_);
        if (!caption.isEmpty()) text_block(caption, font(8, false, true), 1);
        const double w = width_ / static_cast<double>(std::max<std::size_t>(plots.size(), 1));
        for (std::size_t i = 0; i < plots.size(); ++i)
            draw_plot(p_, QRectF(left_ + w * static_cast<double>(i), y_, w, h), plots[i]);
        y_ += h + 3 * mm_;
    }

    void footer() {
        p_.setFont(font(7, false));
        p_.setPen(Qt::darkGray);
        p_.drawText(QRectF(left_, bottom_ + 3 * mm_, width_, 6 * mm_),
                    Qt::AlignRight | Qt::AlignTop,
                    QString("IMU Workbench report - page %1").arg(page_));
        p_.setPen(Qt::black);
    }

  private:
    static QFont font(double pt, bool bold, bool italic = false) {
        return detail::font(pt, bold, italic);
    }

    void need(double h) {
        if (y_ + h > bottom_ && y_ > top_) new_page();
    }

    void new_page() {
        footer();
        writer_.newPage();
        ++page_;
        y_ = top_;
    }

    void text_block(const QString& t, const QFont& f, double after_mm) {
        p_.setFont(f);
        p_.setPen(Qt::black);
        const QRectF box(left_, 0, width_, 1e6);
        const QRectF need_rect = p_.boundingRect(box, Qt::TextWordWrap | Qt::AlignLeft, t);
        need(need_rect.height());
        p_.drawText(QRectF(left_, y_, width_, need_rect.height() + 1),
                    Qt::TextWordWrap | Qt::AlignLeft, t);
        y_ += need_rect.height() + after_mm * mm_;
    }

    QPdfWriter& writer_;
    QPainter& p_;
    double mm_ = 1, left_ = 0, top_ = 0, width_ = 0, bottom_ = 0, y_ = 0;
    int page_ = 1;
};

}  // namespace

RenderResult write_pdf(const Document& doc, const QString& path, const ProgressFn& progress) {
    RenderResult r;
    {
        QFile probe(path);
        if (!probe.open(QIODevice::WriteOnly | QIODevice::Truncate)) {
            r.status = Status::Error;
            r.message = (path + ": cannot be written: " + probe.errorString()).toStdString();
            return r;
        }
    }
    bool cancelled = false;
    {
        QPdfWriter writer(path);
        writer.setResolution(kDpi);
        writer.setTitle(doc.title);
        writer.setCreator("IMU Workbench");
        writer.setPageLayout(
            QPageLayout(QPageSize(QPageSize::A4), QPageLayout::Portrait, QMarginsF(0, 0, 0, 0)));
        QPainter painter;
        if (!painter.begin(&writer)) {
            r.status = Status::Error;
            r.message = (path + ": the PDF writer could not start").toStdString();
            return r;
        }
        PdfLayout lay(writer, painter);
        lay.title(doc.title, doc.subtitle);
        const double n = static_cast<double>(std::max<std::size_t>(doc.blocks.size(), 1));
        for (std::size_t i = 0; i < doc.blocks.size(); ++i) {
            if (!report_progress(progress, static_cast<double>(i) / n)) {
                cancelled = true;
                break;
            }
            const Block& b = doc.blocks[i];
            switch (b.kind) {
                case Block::Kind::Heading:
                    lay.heading(b.text, false);
                    break;
                case Block::Kind::Subheading:
                    lay.heading(b.text, true);
                    break;
                case Block::Kind::Paragraph:
                    lay.paragraph(b.text);
                    break;
                case Block::Kind::Table:
                    lay.table(b.table, b.text);
                    break;
                case Block::Kind::Plots:
                    lay.plots(b.plots, b.height_mm, b.text);
                    break;
            }
        }
        lay.footer();
        painter.end();
        r.pages = lay.pages();
    }
    if (cancelled) {
        QFile::remove(path);
        r.status = Status::Cancelled;
        r.message = "cancelled";
        r.pages = 0;
        return r;
    }
    report_progress(progress, 1.0);
    return r;
}

}  // namespace imuwb::render
