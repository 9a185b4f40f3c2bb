#pragma once
// The one font family of every plot, table and page, with ligatures off (a tiny absolute letter
// spacing makes Qt skip them), so that text copied from a PDF reads "field", not "ﬁeld".
#include <QFont>

namespace imuwb::render::detail {

inline QFont font(double point_size, bool bold = false, bool italic = false) {
    QFont f("DejaVu Sans");
    f.setPointSizeF(point_size);
    f.setBold(bold);
    f.setItalic(italic);
    f.setLetterSpacing(QFont::AbsoluteSpacing, 0.1);
    return f;
}

}  // namespace imuwb::render::detail
