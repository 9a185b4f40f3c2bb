// File > Open with Options (open_options_dialog.hpp).
#include "open_options_dialog.hpp"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QVBoxLayout>

#include "imuwb/matlab/mat_file.hpp"
#include "imuwb/pipeline/quantity.hpp"
#include "imuwb/session/csv.hpp"

namespace imuwb::ui {

OpenOptionsDialog::OpenOptionsDialog(const QString& path, QWidget* parent) : QDialog(parent) {
    setWindowTitle(tr("Open with options"));
    setObjectName(QStringLiteral("openOptionsDialog"));
    path_ = new QLineEdit(path);
    auto* browse = new QPushButton(tr("Browse..."));
    auto* path_row = new QHBoxLayout;
    path_row->addWidget(path_, 1);
    path_row->addWidget(browse);
    rate_ = new QDoubleSpinBox;
    rate_->setRange(0.0, 100000.0);
    rate_->setDecimals(3);
    rate_->setSuffix(tr(" Hz"));
    rate_->setSpecialValueText(tr("from the file"));
    rate_->setToolTip(tr("For files without time stamps (raw logs, bare columns, .mat)  (--rate)"));
    topic_ = new QLineEdit;
    topic_->setPlaceholderText(tr("the only IMU topic"));
    variable_ = new QLineEdit;
    variable_->setPlaceholderText(tr("the first usable one"));
    mat_columns_ = new QLineEdit;
    mat_columns_->setPlaceholderText(tr("guessed, e.g. time,gyro_x,gyro_y,gyro_z"));
    mat_columns_->setToolTip(
        tr("The columns of a plain MATLAB matrix, as the load warning prints "
           "them (--mat-columns)"));
    time_column_ = new QLineEdit;
    time_column_->setPlaceholderText(tr("guessed; - for none"));
    time_unit_ = new QComboBox;
    for (const char* u : {"auto", "s", "ms", "us", "ns"})
        time_unit_->addItem(QString::fromLatin1(u));
    quantity_ = new QComboBox;
    quantity_->addItem(tr("as the columns are named"));
    quantity_->addItem(QStringLiteral("gyro"));
    quantity_->addItem(QStringLiteral("accel"));
    quantity_->addItem(QStringLiteral("mag"));
    quantity_->setToolTip(tr("What columns of an unknown quantity measure (--quantity)"));
    unit_ = new QLineEdit;
    unit_->setPlaceholderText(tr("SI; e.g. deg/s, g, uT"));
    error_ = new QLabel;
    error_->setWordWrap(true);
    error_->setObjectName(QStringLiteral("openOptionsError"));

    auto* form = new QFormLayout;
    form->addRow(tr("File"), path_row);
    form->addRow(tr("Sample rate"), rate_);
    form->addRow(tr("Bag topic"), topic_);
    form->addRow(tr("MATLAB variable"), variable_);
    form->addRow(tr("MATLAB columns"), mat_columns_);
    form->addRow(tr("CSV time column"), time_column_);
    form->addRow(tr("CSV time unit"), time_unit_);
    form->addRow(tr("Columns measure"), quantity_);
    form->addRow(tr("in unit"), unit_);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Open | QDialogButtonBox::Cancel);
    auto* box = new QVBoxLayout(this);
    box->addLayout(form);
    box->addWidget(error_);
    box->addWidget(buttons);
    connect(buttons, &QDialogButtonBox::accepted, this, &OpenOptionsDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString p = QFileDialog::getOpenFileName(this, tr("Open a session"), path_->text());
        if (!p.isEmpty()) path_->setText(p);
    });
}

std::optional<LoadRequest> OpenOptionsDialog::request(QString* error) const {
    const auto fail = [&](const QString& why) -> std::optional<LoadRequest> {
        if (error) *error = why;
        return std::nullopt;
    };
    LoadRequest r;
    r.path = path_->text().trimmed();
    if (r.path.isEmpty()) return fail(tr("File: choose the file to open"));
    if (!QFileInfo::exists(r.path)) return fail(tr("File: %1 does not exist").arg(r.path));
    r.options.rate_hz = rate_->value();
    r.options.topic = topic_->text().trimmed().toStdString();
    r.options.variable = variable_->text().trimmed().toStdString();
    if (const QString spec = mat_columns_->text().trimmed(); !spec.isEmpty()) {
        matlab::ColumnLayout layout;
        std::string why;
        if (!matlab::parse_layout_spec(spec.toStdString(), layout, why))
            return fail(tr("MATLAB columns: %1").arg(QString::fromStdString(why)));
        r.options.mat_layout = layout;
    }
    r.options.csv.time_column = time_column_->text().trimmed().toStdString();
    if (time_unit_->currentIndex() > 0) {
        session::TimeUnit u{};
        if (!session::parse_time_unit(time_unit_->currentText().toStdString(), u))
            return fail(
                tr("CSV time unit: %1 is not s, ms, us or ns").arg(time_unit_->currentText()));
        r.options.csv.time_unit = u;
    }
    if (quantity_->currentIndex() > 0) {
        session::Quantity q{};
        if (!pipeline::parse_quantity(quantity_->currentText().toStdString(), q))
            return fail(tr("Columns measure: %1").arg(quantity_->currentText()));
        r.quantity = q;
        r.unit = unit_->text().trimmed().toStdString();
    } else if (!unit_->text().trimmed().isEmpty()) {
        return fail(tr("in unit: say what the columns measure (gyro, accel or mag) first"));
    }
    return r;
}

void OpenOptionsDialog::accept() {
    QString why;
    if (!request(&why)) {
        error_->setText(why);
        return;
    }
    error_->clear();
    QDialog::accept();
}

}  // namespace imuwb::ui
