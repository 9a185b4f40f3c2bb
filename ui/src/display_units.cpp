#include "display_units.hpp"

#include <cmath>

#include <QObject>

#include "imuwb/common/axis_ticks.hpp"
#include "imuwb/noise/units.hpp"

namespace imuwb::ui {

QString group_title(Group g) {
    switch (g) {
        case Group::Gyro:
            return QObject::tr("Gyroscope");
        case Group::Accel:
            return QObject::tr("Accelerometer");
        case Group::Mag:
            return QObject::tr("Magnetometer");
        case Group::Attitude:
            return QObject::tr("Attitude");
    }
    return {};
}

std::vector<std::string> group_channels(Group g) {
    switch (g) {
        case Group::Gyro:
            return {"gyro_x", "gyro_y", "gyro_z"};
        case Group::Accel:
            return {"accel_x", "accel_y", "accel_z"};
        case Group::Mag:
            return {"mag_x", "mag_y", "mag_z"};
        case Group::Attitude:
            return {"yaw", "pitch", "roll"};
    }
    return {};
}

QStringList group_units(Group g) {
    switch (g) {
        case Group::Gyro:
            return {QStringLiteral("rad/s"), QStringLiteral("\u00b0/s")};
        case Group::Accel:
            return {QStringLiteral("m/s\u00b2"), QStringLiteral("g")};
        case Group::Mag:
            return {QStringLiteral("T"), QStringLiteral("Gauss"), QStringLiteral("\u00b5T")};
        case Group::Attitude:
            return {QStringLiteral("\u00b0"), QStringLiteral("rad")};
    }
    return {};
}

QString si_unit(Group g) {
    switch (g) {
        case Group::Gyro:
            return QStringLiteral("rad/s");
        case Group::Accel:
            return QStringLiteral("m/s^2");
        case Group::Mag:
            return QStringLiteral("T");
        case Group::Attitude:
            return QStringLiteral("rad");
    }
    return {};
}

double si_to(Group g, const QString& unit) {
    try {
        return noise::conversion_factor(noise::Unit::parse(si_unit(g).toStdString()),
                                        noise::Unit::parse(unit.toStdString()));
    } catch (const std::exception&) {
        return 1.0;
    }
}

QString axis_label(const std::string& channel) {
    const auto us = channel.rfind('_');
    return QString::fromStdString(us == std::string::npos ? channel : channel.substr(us + 1));
}

QString offset_name(const QString& name, double shown, const QString& unit) {
    if (shown == 0.0 || !std::isfinite(shown)) return name;
    const ticks::Prefix p = ticks::prefix_for(std::abs(shown));  // 47e-6 T: 47 uT
    return name + (shown < 0 ? QStringLiteral(" + ") : QStringLiteral(" \u2212 ")) +
           QString::fromStdString(noise::format_number(std::abs(shown) * p.factor, 4)) +
           (unit.isEmpty()
                ? QString()
                : QStringLiteral(" ") + shown_unit(QString::fromStdString(p.display) + unit));
}

QString shown_unit(const QString& unit) {
    return QString::fromStdString(noise::unit_display(unit.toStdString()));
}

}  // namespace imuwb::ui
