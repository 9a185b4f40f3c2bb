#include "parameter_view.hpp"

#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QScrollArea>

#include "display_units.hpp"
#include "imuwb/noise/datasheet.hpp"
#include "imuwb/noise/units.hpp"

namespace imuwb::ui {

namespace {
QString q(const std::string& s) {
    return QString::fromStdString(s);
}
}  // namespace

ParameterView::ParameterView(QWidget* parent) : QWidget(parent) {
    datasheet_ = new QComboBox;
    datasheet_->setObjectName(QStringLiteral("datasheetProfile"));
    datasheet_->addItem(tr("(none)"), QString());
    const auto lib = noise::load_datasheets(noise::default_datasheet_dirs());
    for (const auto& d : lib.sheets) {
        QString label = q(d.model);
        if (!d.vendor.empty()) label += QStringLiteral(" (%1)").arg(q(d.vendor));
        datasheet_->addItem(label, q(d.model));
    }
    const int vn =
        datasheet_->findData(QStringLiteral("VN-100"), Qt::UserRole, Qt::MatchFixedString);
    datasheet_->setCurrentIndex(vn >= 0 ? vn : (datasheet_->count() > 1 ? 1 : 0));
    connect(datasheet_, &QComboBox::currentIndexChanged, this, &ParameterView::datasheetChanged);
    method_ = new QComboBox;
    method_->setObjectName(QStringLiteral("parameterMethod"));
    method_->addItem(tr("fit, else slope read-off"), static_cast<int>(MethodChoice::Best));
    method_->addItem(tr("weighted fit (all five terms)"), static_cast<int>(MethodChoice::Fit));
    method_->addItem(tr("slope read-off (IEEE 952)"), static_cast<int>(MethodChoice::Slope));
    connect(method_, &QComboBox::currentIndexChanged, this, &ParameterView::rebuild);
    auto* form = new QFormLayout;
    form->addRow(tr("Datasheet"), datasheet_);
    form->addRow(tr("Method"), method_);

    tables_ = new QWidget;
    tables_layout_ = new QVBoxLayout(tables_);
    auto* scroll = new QScrollArea;
    scroll->setWidgetResizable(true);
    scroll->setWidget(tables_);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addWidget(scroll, 1);
}

std::string ParameterView::datasheet() const {
    return datasheet_->currentData().toString().toStdString();
}

void ParameterView::setDatasheet(const QString& model) {
    const int i = datasheet_->findData(model, Qt::UserRole, Qt::MatchFixedString);
    if (i >= 0) datasheet_->setCurrentIndex(i);
}

void ParameterView::setUnit(const std::string& sensor, const std::string& key,
                            const std::string& unit) {
    units_[sensor + "/" + key] = unit;
    rebuild();
}

QTableWidget* ParameterView::table(const std::string& sensor) const {
    auto it = by_sensor_.find(sensor);
    return it == by_sensor_.end() ? nullptr : it->second;
}

void ParameterView::setReport(std::shared_ptr<const pipeline::AnalysisReport> r) {
    report_ = std::move(r);
    rebuild();
}

void ParameterView::rebuild() {
    while (QLayoutItem* item = tables_layout_->takeAt(0)) {
        delete item->widget();
        delete item;
    }
    by_sensor_.clear();
    notes_.clear();
    if (!report_) return;
    data_ = build_parameter_table(
        *report_, static_cast<MethodChoice>(method_->currentData().toInt()), units_);
    for (const auto& sec : data_.sections) {
        auto* title = new QLabel(QStringLiteral("<b>%1</b>").arg(q(sec.sensor)));
        tables_layout_->addWidget(title);
        auto* t = new QTableWidget;
        t->setObjectName(QStringLiteral("parameterTable_%1").arg(q(sec.sensor)));
        t->setEditTriggers(QAbstractItemView::NoEditTriggers);
        const auto& chans = sec.rows.front().channels;
        // The datasheet figure beside the term, before the (wide) per-axis values, so that it
        // stays in view next to them at any window width.
        QStringList header = {tr("term"), tr("unit"), tr("datasheet")};
        for (const auto& c : chans)
            header << q(c);
        t->setColumnCount(static_cast<int>(header.size()));
        t->setHorizontalHeaderLabels(header);
        t->setRowCount(static_cast<int>(sec.rows.size()));
        int row = 0;
        for (const auto& r : sec.rows) {
            t->setItem(row, 0, new QTableWidgetItem(q(r.label)));
            auto* unit = new QComboBox;
            unit->setObjectName(QStringLiteral("unit_%1_%2").arg(q(sec.sensor), q(r.key)));
            // Shown as a reader reads it ("°/√h"), kept as the unit's ASCII spelling.
            for (const auto& u : parameter_units(sec.quantity, r.key))
                unit->addItem(shown_unit(q(u)), q(u));
            unit->setCurrentIndex(std::max(0, unit->findData(q(r.unit))));
            const std::string sensor = sec.sensor, key = r.key;
            connect(unit, &QComboBox::activated, this, [this, unit, sensor, key](int i) {
                const QString u = unit->itemData(i).toString();
                QMetaObject::invokeMethod(
                    this, [this, sensor, key, u] { setUnit(sensor, key, u.toStdString()); },
                    Qt::QueuedConnection);  // rebuild deletes the combo: not from its own signal
            });
            t->setCellWidget(row, 1, unit);
            for (std::size_t i = 0; i < r.cells.size(); ++i) {
                const auto& c = r.cells[i];
                QString text = tr("unresolved");
                if (c.resolved) {
                    text = q(noise::format_number(c.value, 4));
                    if (c.uncertainty > 0)
                        text += QStringLiteral(" ± ") + q(noise::format_number(c.uncertainty, 2));
                    text += QStringLiteral(" (%1)").arg(q(c.method));
                }
                // Only a "max" limit gets within / outside; a typical figure the ratio.
                const QString mark = c.verdict == "within"    ? QStringLiteral("  ✓ ")
                                     : c.verdict == "outside" ? QStringLiteral("  ✗ ")
                                     : c.verdict.empty()      ? QString()
                                                              : QStringLiteral("  ~ ");
                if (!c.verdict_label.empty()) text += mark + q(c.verdict_label);
                auto* item = new QTableWidgetItem(text);
                item->setData(Qt::UserRole, c.resolved ? QVariant(c.value) : QVariant());
                item->setToolTip(c.resolved ? q(c.method) : q(c.reason));
                if (c.verdict == "within") item->setBackground(QColor(120, 200, 120, 90));
                if (c.verdict == "marginal") item->setBackground(QColor(230, 200, 60, 90));
                if (c.verdict == "outside") item->setBackground(QColor(230, 80, 60, 90));
                t->setItem(row, static_cast<int>(kFirstChannelColumn + i), item);
            }
            t->setItem(row, kDatasheetColumn,
                       new QTableWidgetItem(r.spec.empty() ? QStringLiteral("-") : q(r.spec)));
            ++row;
        }
        t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
        t->setMinimumHeight(t->verticalHeader()->length() + t->horizontalHeader()->height() + 8);
        tables_layout_->addWidget(t);
        by_sensor_[sec.sensor] = t;
    }
    QStringList notes;
    // Why a channel has no noise terms at all (MDEV chosen, too short), once each.
    for (const auto& c : report_->channels)
        if (c.noise && c.noise->status != Status::Ok) {
            const QString m = tr("No noise terms: %1").arg(q(c.noise->message));
            if (!notes.contains(m)) notes << m;
        }
    for (const auto& c : report_->channels)
        if (c.noise && c.noise->fit.periodic.found)
            notes << q(c.name + ": " + noise::describe(c.noise->fit.periodic));
    // How well the fitted model explains each curve (chi^2/dof, and where it does not).
    for (const auto& c : report_->channels)
        if (c.noise && c.noise->status == Status::Ok && c.noise->fit.adequacy.evaluated)
            notes << q(c.name + " fit: " + noise::describe(c.noise->fit.adequacy));
    if (report_->tau0 > 0) notes << q(noise::lower_asymptote_rule(report_->tau0));
    for (const auto& n : report_->notes)
        notes << q(n);
    notes_ = notes.join(QLatin1Char('\n'));
    if (!notes.isEmpty()) {
        auto* l = new QLabel(notes_);
        l->setWordWrap(true);
        tables_layout_->addWidget(l);
    }
    tables_layout_->addStretch();
}

}  // namespace imuwb::ui
