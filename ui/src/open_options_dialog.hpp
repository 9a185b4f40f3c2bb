#pragma once
// File > Open with Options: the loader settings that the loaders' warnings name ("give the
// rate", a MATLAB column layout, a CSV time column and its unit, what bare columns measure), as
// `imuwb` takes them on the command line (--rate, --topic, --variable, --mat-columns,
// --time-column, --time-unit, --quantity, --unit). Validated before anything is loaded.
#include <optional>
#include <string>

#include <QDialog>

#include "imuwb/io/open.hpp"
#include "imuwb/session/session.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;

namespace imuwb::ui {

// What to load and how.
struct LoadRequest {
    QString path;
    io::OpenOptions options;
    // Every channel of an unknown quantity measures this, read in `unit` (empty: SI).
    std::optional<session::Quantity> quantity;
    std::string unit;
};

class OpenOptionsDialog : public QDialog {
    Q_OBJECT
  public:
    explicit OpenOptionsDialog(const QString& path = {}, QWidget* parent = nullptr);

    // The fields' request, or nullopt with `error` saying which field is wrong and why.
    std::optional<LoadRequest> request(QString* error = nullptr) const;

    QLineEdit* pathEdit() const { return path_; }
    QDoubleSpinBox* rateBox() const { return rate_; }
    QLineEdit* matColumnsEdit() const { return mat_columns_; }
    QLineEdit* timeColumnEdit() const { return time_column_; }
    QComboBox* timeUnitBox() const { return time_unit_; }
    QComboBox* quantityBox() const { return quantity_; }
    QLineEdit* unitEdit() const { return unit_; }
    QLineEdit* topicEdit() const { return topic_; }
    QLineEdit* variableEdit() const { return variable_; }

    void accept() override;  // refuses (the reason shown) while a field is wrong

  private:
    QLineEdit* path_ = nullptr;
    QDoubleSpinBox* rate_ = nullptr;
    QLineEdit* topic_ = nullptr;
    QLineEdit* variable_ = nullptr;
    QLineEdit* mat_columns_ = nullptr;
    QLineEdit* time_column_ = nullptr;
    QComboBox* time_unit_ = nullptr;
    QComboBox* quantity_ = nullptr;
    QLineEdit* unit_ = nullptr;
    QLabel* error_ = nullptr;
};

}  // namespace imuwb::ui
