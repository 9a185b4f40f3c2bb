// One plot as SVG, PNG or a one-page PDF.
#include <QBuffer>
#include <QFile>
#include <QPageLayout>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QSvgGenerator>

#include "imuwb/render/plot.hpp"

namespace imuwb::render {
namespace {

constexpr int kSvgDpi = 72;  // 1 SVG user unit = 1 pt

void render_svg(const Plot& plot, QSizeF size_pt, QIODevice* dev) {
    QSvgGenerator gen;
    gen.setOutputDevice(dev);
    gen.setResolution(kSvgDpi);
    gen.setSize(size_pt.toSize());
    gen.setViewBox(QRectF(QPointF(0, 0), size_pt));
    gen.setTitle(plot.title);
    QPainter p(&gen);
    p.fillRect(QRectF(QPointF(0, 0), size_pt), Qt::white);
    draw_plot(p, QRectF(QPointF(0, 0), size_pt), plot);
}

bool fail(QString* error, const QString& path, const QString& why) {
    if (error) *error = path + ": " + why;
    return false;
}

}  // namespace

QByteArray plot_svg(const Plot& plot, QSizeF size_pt) {
    QByteArray bytes;
    QBuffer buf(&bytes);
    buf.open(QIODevice::WriteOnly);
    render_svg(plot, size_pt, &buf);
    return bytes;
}

QImage plot_image(const Plot& plot, QSizeF size_pt, double dpi) {
    const QSize px((size_pt * dpi / 72.0).toSize());
    QImage img(px, QImage::Format_RGB32);
    img.setDotsPerMeterX(static_cast<int>(dpi / 0.0254));
    img.setDotsPerMeterY(static_cast<int>(dpi / 0.0254));
    img.fill(Qt::white);
    QPainter p(&img);
    draw_plot(p, QRectF(QPointF(0, 0), QSizeF(px)), plot);
    return img;
}

bool write_plot_svg(const Plot& plot, const QString& path, QSizeF size_pt, QString* error) {
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate))
        return fail(error, path, "cannot be written: " + f.errorString());
    render_svg(plot, size_pt, &f);
    return true;
}

bool write_plot_png(const Plot& plot, const QString& path, QSizeF size_pt, double dpi,
                    QString* error) {
    if (!plot_image(plot, size_pt, dpi).save(path, "PNG"))
        return fail(error, path, "cannot be written as PNG");
    return true;
}

bool write_plot_pdf(const Plot& plot, const QString& path, QSizeF size_pt, QString* error) {
    {
        QFile probe(path);
        if (!probe.open(QIODevice::WriteOnly | QIODevice::Truncate))
            return fail(error, path, "cannot be written: " + probe.errorString());
    }
    QPdfWriter writer(path);
    writer.setResolution(600);
    writer.setPageLayout(QPageLayout(QPageSize(size_pt, QPageSize::Point), QPageLayout::Portrait,
                                     QMarginsF(0, 0, 0, 0)));
    QPainter p(&writer);
    draw_plot(p, QRectF(0, 0, writer.width(), writer.height()), plot);
    return true;
}

}  // namespace imuwb::render
