#include "table_layout.hpp"

#include <algorithm>

#include <QFontMetricsF>
#include <QPaintDevice>
#include <QPainter>

#include "fonts.hpp"

namespace imuwb::render {

TableLayout layout_table(const Table& t, double width, QPaintDevice* device) {
    TableLayout lay;
    std::size_t cols = static_cast<std::size_t>(t.header.size());
    for (const auto& r : t.rows)
        cols = std::max(cols, static_cast<std::size_t>(r.size()));
    const double pt = device ? device->logicalDpiY() / 72.0 : 1.0;
    for (double size = 7.5; size >= 4.5; size -= 0.5) {
        lay.font = detail::font(size);
        QFont bold = lay.font;
        bold.setBold(true);
        const QFontMetricsF fm(lay.font, device), bfm(bold, device);
        lay.padding = 2.0 * pt * size / 7.5;
        lay.widths.assign(cols, 0.0);
        for (std::size_t c = 0; c < cols && c < static_cast<std::size_t>(t.header.size()); ++c)
            lay.widths[c] = bfm.horizontalAdvance(t.header[static_cast<qsizetype>(c)]);
        for (const auto& r : t.rows)
            for (std::size_t c = 0; c < static_cast<std::size_t>(r.size()); ++c)
                lay.widths[c] =
                    std::max(lay.widths[c], fm.horizontalAdvance(r[static_cast<qsizetype>(c)]));
        double total = 0;
        for (auto& w : lay.widths) {
            w += 2 * lay.padding;
            total += w;
        }
        lay.row_height = fm.height() * 1.4;
        if (total <= width || size <= 4.5) {
            if (total < width && total > 0) {
                // Spread the spare width, but keep narrow tables narrow.
                const double spare = std::min(width - total, total * 0.5);
                for (auto& w : lay.widths)
                    w += spare * w / total;
            }
            break;
        }
    }
    return lay;
}

void draw_table_row(QPainter& p, const TableLayout& lay, const QStringList& cells, double x,
                    double y, bool header, const std::vector<int>& left_columns) {
    p.save();
    QFont f = lay.font;
    f.setBold(header);
    p.setFont(f);
    double total = 0;
    for (double w : lay.widths)
        total += w;
    if (header) p.fillRect(QRectF(x, y, total, lay.row_height), QColor(230, 235, 242));
    p.setPen(QPen(QColor(200, 200, 200), 0));
    p.drawLine(QPointF(x, y + lay.row_height), QPointF(x + total, y + lay.row_height));
    p.setPen(Qt::black);
    double cx = x;
    for (std::size_t c = 0; c < lay.widths.size(); ++c) {
        const QString text = c < static_cast<std::size_t>(cells.size())
                                 ? cells[static_cast<qsizetype>(c)]
                                 : QString();
        const bool left = header || std::find(left_columns.begin(), left_columns.end(),
                                              static_cast<int>(c)) != left_columns.end();
        p.drawText(QRectF(cx + lay.padding, y, lay.widths[c] - 2 * lay.padding, lay.row_height),
                   (left ? Qt::AlignLeft : Qt::AlignRight) | Qt::AlignVCenter, text);
        cx += lay.widths[c];
    }
    p.restore();
}

}  // namespace imuwb::render
