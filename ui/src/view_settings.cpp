#include "view_settings.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QRegularExpression>
#include <QSplitter>

namespace imuwb::ui {

namespace {

// In restore order: a combo whose choices depend on another comes after it (allanUnit after
// allanSensor).
const QRegularExpression kCombos(QStringLiteral(
    "^(overviewUnit\\d+|liveUnit\\d+|liveWindow|allanSensor|allanUnit|allanEstimator|allanGrid)$"));
const QRegularExpression kSpins(QStringLiteral("^(allanConfidence)$"));
const QRegularExpression kChecks(
    QStringLiteral("^(overviewRemoveOffsets|overviewPlotPerAxis|liveRemoveOffsets)$"));

QString key(const QString& kind, const QString& name) {
    return QStringLiteral("view/%1/%2").arg(kind, name);
}

template <class W>
QList<W*> named(QWidget* root, const QRegularExpression& re) {
    QList<W*> out;
    for (W* w : root->findChildren<W*>())
        if (re.match(w->objectName()).hasMatch()) out.push_back(w);
    return out;
}

}  // namespace

void save_view_settings(const QWidget* root, QSettings& s) {
    auto* r = const_cast<QWidget*>(root);  // findChildren is not const; nothing is changed
    for (QComboBox* c : named<QComboBox>(r, kCombos))
        s.setValue(key(QStringLiteral("combo"), c->objectName()), c->currentText());
    for (QDoubleSpinBox* d : named<QDoubleSpinBox>(r, kSpins))
        s.setValue(key(QStringLiteral("spin"), d->objectName()), d->value());
    for (QCheckBox* b : named<QCheckBox>(r, kChecks))
        s.setValue(key(QStringLiteral("check"), b->objectName()), b->isChecked());
    for (QSplitter* sp : r->findChildren<QSplitter*>())
        if (!sp->objectName().isEmpty())
            s.setValue(key(QStringLiteral("splitter"), sp->objectName()), sp->saveState());
}

void restore_view_settings(QWidget* root, const QSettings& s) {
    // findChildren lists them in creation order, which is the order they depend on each other.
    for (QComboBox* c : named<QComboBox>(root, kCombos)) {
        const QVariant v = s.value(key(QStringLiteral("combo"), c->objectName()));
        if (!v.isValid()) continue;
        const int i = c->findText(v.toString());
        if (i >= 0) c->setCurrentIndex(i);
    }
    for (QDoubleSpinBox* d : named<QDoubleSpinBox>(root, kSpins)) {
        const QVariant v = s.value(key(QStringLiteral("spin"), d->objectName()));
        if (v.isValid()) d->setValue(v.toDouble());
    }
    for (QCheckBox* b : named<QCheckBox>(root, kChecks)) {
        const QVariant v = s.value(key(QStringLiteral("check"), b->objectName()));
        if (v.isValid()) b->setChecked(v.toBool());
    }
    for (QSplitter* sp : root->findChildren<QSplitter*>()) {
        if (sp->objectName().isEmpty()) continue;
        const QVariant v = s.value(key(QStringLiteral("splitter"), sp->objectName()));
        if (v.isValid()) sp->restoreState(v.toByteArray());
    }
}

}  // namespace imuwb::ui
