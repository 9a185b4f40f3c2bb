#pragma once
// A calibration as the VN-100 holds it: values for registers 23 (magnetometer), 25
// (accelerometer) and 84 (gyro), each output = C (measured - B) (protocol/compensation.hpp).
// Every calibration file carries them under "registers" ({"23": {"C": [9 row-major], "B": [3],
// "unit": "G"}}), which is what `imuwb calibrate apply` writes to a unit, and under "applied" what
// the unit held before (the rollback), once it has been applied.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "imuwb/protocol/compensation.hpp"

namespace imuwb::calib {

struct RegisterValue {
    int reg = protocol::reg::MagCompensation;
    protocol::Compensation value;
};

nlohmann::json registers_json(const std::vector<RegisterValue>& values);
// The "registers" object of a calibration file. Throws std::invalid_argument naming the entry
// and what was expected.
std::vector<RegisterValue> registers_from_json(const nlohmann::json& registers);
nlohmann::json compensation_json(const protocol::Compensation& c);
protocol::Compensation compensation_from_json(const nlohmann::json& j, const std::string& path);

// A fit made on data that already passed through (C_old, B_old): the register must hold
// C = C_fit C_old and B = B_old + C_old^-1 B_fit (sensor-calibration.md 1.5). Throws
// std::invalid_argument when C_old is singular.
protocol::Compensation on_top_of(const protocol::Compensation& old_value,
                                 const protocol::Compensation& fit);

}  // namespace imuwb::calib
