// Calibration register values in files (registers.hpp).
#include "imuwb/calib/registers.hpp"

#include <stdexcept>

#include <Eigen/Dense>

namespace imuwb::calib {
namespace {

Eigen::Matrix3d matrix_of(const protocol::Compensation& c) {
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k)
            m(r, k) = c.c[static_cast<std::size_t>(3 * r + k)];
    return m;
}

}  // namespace

nlohmann::json compensation_json(const protocol::Compensation& c) {
    return {{"C", c.c}, {"B", c.b}};
}

protocol::Compensation compensation_from_json(const nlohmann::json& j, const std::string& path) {
    const auto numbers = [&](const char* key, std::size_t n, double* out) {
        if (!j.is_object() || !j.contains(key) || !j.at(key).is_array() || j.at(key).size() != n)
            throw std::invalid_argument(path + "/" + key + ": expected an array of " +
                                        std::to_string(n) + " numbers");
        for (std::size_t i = 0; i < n; ++i) {
            const auto& v = j.at(key)[i];
            if (!v.is_number())
                throw std::invalid_argument(path + "/" + key + "/" + std::to_string(i) +
                                            ": expected a number");
            out[i] = v.get<double>();
        }
    };
    protocol::Compensation c;
    numbers("C", 9, c.c.data());
    numbers("B", 3, c.b.data());
    return c;
}

nlohmann::json registers_json(const std::vector<RegisterValue>& values) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& v : values) {
        auto e = compensation_json(v.value);
        e["unit"] = protocol::compensation_bias_unit(v.reg);
        e["name"] = protocol::compensation_name(v.reg);
        j[std::to_string(v.reg)] = e;
    }
    return j;
}

std::vector<RegisterValue> registers_from_json(const nlohmann::json& registers) {
    if (!registers.is_object() || registers.empty())
        throw std::invalid_argument(
            "/registers: expected an object of register values ({\"23\": {\"C\": [...], \"B\": "
            "[...]}})");
    std::vector<RegisterValue> out;
    for (const auto& [key, value] : registers.items()) {
        int reg = -1;
        try {
            std::size_t used = 0;
            reg = std::stoi(key, &used);
            if (used != key.size()) reg = -1;
        } catch (const std::exception&) {
            reg = -1;
        }
        if (!protocol::is_compensation_register(reg))
            throw std::invalid_argument("/registers/" + key +
                                        ": not a compensation register (23, 25 or 84)");
        out.push_back({reg, compensation_from_json(value, "/registers/" + key)});
    }
    return out;
}

protocol::Compensation on_top_of(const protocol::Compensation& old_value,
                                 const protocol::Compensation& fit) {
    const Eigen::Matrix3d c_old = matrix_of(old_value), c_fit = matrix_of(fit);
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(c_old);
    if (!lu.isInvertible())
        throw std::invalid_argument("the unit's compensation matrix is singular: cannot combine");
    const Eigen::Vector3d b_old(old_value.b[0], old_value.b[1], old_value.b[2]);
    const Eigen::Vector3d b_fit(fit.b[0], fit.b[1], fit.b[2]);
    const Eigen::Matrix3d c = c_fit * c_old;
    const Eigen::Vector3d b = b_old + lu.solve(b_fit);
    protocol::Compensation out;
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k)
            out.c[static_cast<std::size_t>(3 * r + k)] = c(r, k);
    for (int i = 0; i < 3; ++i)
        out.b[static_cast<std::size_t>(i)] = b[i];
    return out;
}

}  // namespace imuwb::calib
