#pragma once
// Column widths and drawing of table rows (shared by the PDF layout and single-table exports).
#include <vector>

#include <QFont>
#include <QStringList>

#include "imuwb/render/document.hpp"

class QPaintDevice;
class QPainter;

namespace imuwb::render {

struct TableLayout {
    QFont font;
    std::vector<double> widths;  // device units
    double row_height = 0;
    double padding = 0;
};

// Widths from the widest cell of each column; the font shrinks (down to 4.5 pt) until the table
// fits `width`, then the spare width is spread over the columns.
TableLayout layout_table(const Table& t, double width, QPaintDevice* device);

void draw_table_row(QPainter& p, const TableLayout& lay, const QStringList& cells, double x,
                    double y, bool header, const std::vector<int>& left_columns);

}  // namespace imuwb::render
