// Noise models from datasheet profiles, JSON and command-line overrides (noise_model.hpp).
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "imuwb/noise/datasheet.hpp"
#include "imuwb/noise/units.hpp"
#include "imuwb/protocol/number.hpp"
#include "imuwb/sim/noise_model.hpp"

namespace imuwb::sim {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Figures the datasheet does not state, and the fixed biases of the simulated unit.
void fill_unstated(NoiseModel& m) {
    for (auto& a : m.gyro)
        if (a.rate_random_walk == 0) a.rate_random_walk = 1.0e-6;  // rad/s^2/sqrt(Hz)
    const double gyro_bias[3] = {2.0e-4, -1.5e-4, 1.0e-4};         // rad/s
    const double accel_bias[3] = {0.02, -0.015, 0.03};             // m/s^2
    for (std::size_t i = 0; i < 3; ++i) {
        m.gyro[i].bias = gyro_bias[i];
        m.accel[i].bias = accel_bias[i];
    }
    m.roll_rad = 0.8 * kDeg;
    m.pitch_rad = -1.2 * kDeg;
    m.yaw_rad = 42.0 * kDeg;
}

// The first comparable entry of `p` in SI, or 0.
double spec_si(const noise::SensorSpec& s, noise::SpecParameter p) {
    for (const auto& e : s.specs) {
        if (e.parameter != p || !e.compare) continue;
        double v = e.value * noise::Unit::parse(e.unit).scale;
        if (p == noise::SpecParameter::BiasInstability && e.sigma_min_convention)
            v /= noise::kFlickerFloor;
        return v;
    }
    return 0.0;
}

void fill_sensor(std::array<AxisNoise, 3>& axes, const noise::SensorSpec* s) {
    if (!s) return;
    AxisNoise a;
    a.white = spec_si(*s, noise::SpecParameter::NoiseDensity);
    a.bias_instability = spec_si(*s, noise::SpecParameter::BiasInstability);
    a.rate_random_walk = spec_si(*s, noise::SpecParameter::RateRandomWalk);
    a.quantization = spec_si(*s, noise::SpecParameter::Quantization);
    axes = {a, a, a};
}

nlohmann::json axis_json(const AxisNoise& a) {
    return {{"N", a.white},        {"B", a.bias_instability}, {"K", a.rate_random_walk},
            {"Q", a.quantization}, {"bias", a.bias},          {"tc", a.tempco}};
}

double number_at(const nlohmann::json& j, const std::string& key, const std::string& path) {
    if (!j.contains(key)) return 0.0;
    const auto& v = j.at(key);
    if (!v.is_number())
        throw std::invalid_argument("noise model: " + path + "/" + key + ": expected a number");
    return v.get<double>();
}

void axes_from_json(std::array<AxisNoise, 3>& axes, const nlohmann::json& j,
                    const std::string& name) {
    if (!j.contains(name)) return;
    const auto& arr = j.at(name);
    if (!arr.is_array() || arr.size() != 3)
        throw std::invalid_argument("noise model: /" + name + ": expected an array of 3 axes");
    for (std::size_t i = 0; i < 3; ++i) {
        const std::string path = "/" + name + "/" + std::to_string(i);
        if (!arr[i].is_object())
            throw std::invalid_argument("noise model: " + path + ": expected an object");
        axes[i].white = number_at(arr[i], "N", path);
        axes[i].bias_instability = number_at(arr[i], "B", path);
        axes[i].rate_random_walk = number_at(arr[i], "K", path);
        axes[i].quantization = number_at(arr[i], "Q", path);
        axes[i].bias = number_at(arr[i], "bias", path);
        axes[i].tempco = number_at(arr[i], "tc", path);
    }
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t'))
        s.remove_suffix(1);
    return s;
}

double* axis_term(AxisNoise& a, std::string_view term) {
    if (term == "N" || term == "white") return &a.white;
    if (term == "B" || term == "bias_instability") return &a.bias_instability;
    if (term == "K" || term == "rate_random_walk") return &a.rate_random_walk;
    if (term == "Q" || term == "quantization") return &a.quantization;
    if (term == "bias") return &a.bias;
    if (term == "tc" || term == "tempco") return &a.tempco;
    return nullptr;
}

}  // namespace

double true_temperature(const NoiseModel& m, double t_s) noexcept {
    double t = m.temperature_C + m.temperature_drift_C_per_h * t_s / 3600.0;
    if (m.temperature_warmup_C != 0.0 && m.temperature_warmup_tau_s > 0)
        t += m.temperature_warmup_C * (1.0 - std::exp(-t_s / m.temperature_warmup_tau_s));
    return t;
}

NoiseModel default_vn100_model() {
    // The figures of resources/datasheets/vn100.json (vectornav-protocol.md section 6).
    NoiseModel m;
    AxisNoise g;
    g.white = 0.0035 * kDeg;                                           // 0.0035 deg/s/sqrt(Hz)
    g.bias_instability = 10.0 * kDeg / 3600.0 / noise::kFlickerFloor;  // sigma_min 10 deg/h
    AxisNoise a;
    a.white = 0.14e-3 * 9.80665;                                    // 0.14 mg/sqrt(Hz)
    a.bias_instability = 0.04e-3 * 9.80665 / noise::kFlickerFloor;  // sigma_min 0.04 mg
    a.rate_random_walk = 5e-5;                                      // m/s^3/sqrt(Hz)
    AxisNoise b;
    b.white = 140e-6 * 1e-4;  // 140 uGauss/sqrt(Hz)
    m.gyro = {g, g, g};
    m.accel = {a, a, a};
    m.mag = {b, b, b};
    fill_unstated(m);
    return m;
}

NoiseModel noise_model_from_datasheet(const noise::Datasheet& sheet) {
    NoiseModel m;
    fill_sensor(m.gyro, sheet.sensor("gyro"));
    fill_sensor(m.accel, sheet.sensor("accel"));
    fill_sensor(m.mag, sheet.sensor("mag"));
    fill_unstated(m);
    return m;
}

NoiseModel noise_model_for_profile(std::string_view name) {
    const auto dirs = noise::default_datasheet_dirs();
    const auto lib = noise::load_datasheets(dirs);
    if (const auto* sheet = lib.find(name)) return noise_model_from_datasheet(*sheet);
    std::string lower;
    for (char c : name)
        if (c != '-' && c != '_' && c != ' ') lower.push_back(static_cast<char>(std::tolower(c)));
    if (lower == "vn100") return default_vn100_model();  // no datasheet folder installed
    std::string msg = "unknown simulator profile '" + std::string(name) + "' (known:";
    for (const auto& s : lib.sheets)
        msg.append(" ").append(s.model);  // (append: GCC 12 -O3 gives a false -Wrestrict on
                                          // "lit" + std::string)
    if (lib.sheets.empty()) msg += " vn100";
    msg += "; datasheet folders searched:";
    for (const auto& d : lib.searched)
        msg.append(" ").append(d.string());
    msg += ")";
    throw std::invalid_argument(msg);
}

nlohmann::json to_json(const NoiseModel& m) {
    nlohmann::json j;
    for (const auto& [name, axes] :
         {std::pair<const char*, const std::array<AxisNoise, 3>*>{"gyro", &m.gyro},
          {"accel", &m.accel},
          {"mag", &m.mag}}) {
        nlohmann::json arr = nlohmann::json::array();
        for (const auto& a : *axes)
            arr.push_back(axis_json(a));
        j[name] = arr;
    }
    j["roll_rad"] = m.roll_rad;
    j["pitch_rad"] = m.pitch_rad;
    j["yaw_rad"] = m.yaw_rad;
    j["earth_field_ned_T"] = {m.earth_field_ned_T.x(), m.earth_field_ned_T.y(),
                              m.earth_field_ned_T.z()};
    j["gravity_m_s2"] = m.gravity_m_s2;
    j["temperature_C"] = m.temperature_C;
    j["temperature_drift_C_per_h"] = m.temperature_drift_C_per_h;
    j["temperature_warmup_C"] = m.temperature_warmup_C;
    j["temperature_warmup_tau_s"] = m.temperature_warmup_tau_s;
    j["tumble_deg_s"] = m.tumble_deg_s;
    j["poses"] = {{"count", m.poses},
                  {"first_s", m.poses_first_s},
                  {"hold_s", m.pose_hold_s},
                  {"move_s", m.pose_move_s}};
    for (const auto& [name, mat] :
         {std::pair<const char*, const Eigen::Matrix3d*>{"accel_matrix", &m.accel_matrix},
          {"gyro_matrix", &m.gyro_matrix}}) {
        j[name] = nlohmann::json::array();
        for (int r = 0; r < 3; ++r)
            j[name].push_back({(*mat)(r, 0), (*mat)(r, 1), (*mat)(r, 2)});
    }
    j["mag_hard_iron_T"] = {m.mag_hard_iron_T.x(), m.mag_hard_iron_T.y(), m.mag_hard_iron_T.z()};
    j["mag_soft_iron"] = nlohmann::json::array();
    for (int r = 0; r < 3; ++r)
        j["mag_soft_iron"].push_back(
            {m.mag_soft_iron(r, 0), m.mag_soft_iron(r, 1), m.mag_soft_iron(r, 2)});
    j["units"] = {{"gyro",
                   {{"N", "rad/s/sqrt(Hz)"},
                    {"B", "rad/s"},
                    {"K", "rad/s^2/sqrt(Hz)"},
                    {"Q", "rad"},
                    {"bias", "rad/s"},
                    {"tc", "rad/s/degC"}}},
                  {"accel",
                   {{"N", "m/s^2/sqrt(Hz)"},
                    {"B", "m/s^2"},
                    {"K", "m/s^3/sqrt(Hz)"},
                    {"Q", "m/s"},
                    {"bias", "m/s^2"},
                    {"tc", "m/s^2/degC"}}},
                  {"mag",
                   {{"N", "T/sqrt(Hz)"},
                    {"B", "T"},
                    {"K", "T/s/sqrt(Hz)"},
                    {"Q", "T*s"},
                    {"bias", "T"},
                    {"tc", "T/degC"}}},
                  {"B_convention", "IEEE 952: Allan floor = 0.664 B"}};
    return j;
}

NoiseModel noise_model_from_json(const nlohmann::json& j) {
    if (!j.is_object()) throw std::invalid_argument("noise model: expected a JSON object");
    NoiseModel m;
    axes_from_json(m.gyro, j, "gyro");
    axes_from_json(m.accel, j, "accel");
    axes_from_json(m.mag, j, "mag");
    m.roll_rad = number_at(j, "roll_rad", "");
    m.pitch_rad = number_at(j, "pitch_rad", "");
    m.yaw_rad = number_at(j, "yaw_rad", "");
    if (j.contains("earth_field_ned_T")) {
        const auto& f = j.at("earth_field_ned_T");
        if (!f.is_array() || f.size() != 3 || !f[0].is_number() || !f[1].is_number() ||
            !f[2].is_number())
            throw std::invalid_argument("noise model: /earth_field_ned_T: expected 3 numbers");
        m.earth_field_ned_T = {f[0].get<double>(), f[1].get<double>(), f[2].get<double>()};
    }
    if (j.contains("gravity_m_s2")) m.gravity_m_s2 = number_at(j, "gravity_m_s2", "");
    if (j.contains("temperature_C")) m.temperature_C = number_at(j, "temperature_C", "");
    m.temperature_drift_C_per_h = number_at(j, "temperature_drift_C_per_h", "");
    m.temperature_warmup_C = number_at(j, "temperature_warmup_C", "");
    if (j.contains("temperature_warmup_tau_s"))
        m.temperature_warmup_tau_s = number_at(j, "temperature_warmup_tau_s", "");
    m.tumble_deg_s = number_at(j, "tumble_deg_s", "");
    if (j.contains("mag_hard_iron_T")) {
        const auto& f = j.at("mag_hard_iron_T");
        if (!f.is_array() || f.size() != 3 || !f[0].is_number() || !f[1].is_number() ||
            !f[2].is_number())
            throw std::invalid_argument("noise model: /mag_hard_iron_T: expected 3 numbers");
        m.mag_hard_iron_T = {f[0].get<double>(), f[1].get<double>(), f[2].get<double>()};
    }
    if (j.contains("mag_soft_iron")) {
        const auto& f = j.at("mag_soft_iron");
        const auto bad = [] {
            return std::invalid_argument(
                "noise model: /mag_soft_iron: expected 3 rows of 3 numbers");
        };
        if (!f.is_array() || f.size() != 3) throw bad();
        for (std::size_t r = 0; r < 3; ++r) {
            if (!f[r].is_array() || f[r].size() != 3) throw bad();
            for (std::size_t c = 0; c < 3; ++c) {
                if (!f[r][c].is_number()) throw bad();
                m.mag_soft_iron(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
                    f[r][c].get<double>();
            }
        }
    }
    return m;
}

void apply_overrides(NoiseModel& m, std::string_view spec) {
    std::size_t pos = 0;
    while (pos <= spec.size()) {
        std::size_t comma = spec.find(',', pos);
        if (comma == std::string_view::npos) comma = spec.size();
        const std::string_view token = trim(spec.substr(pos, comma - pos));
        pos = comma + 1;
        if (token.empty()) {
            if (comma >= spec.size()) break;
            continue;
        }
        const auto eq = token.find('=');
        if (eq == std::string_view::npos)
            throw std::invalid_argument("noise override '" + std::string(token) +
                                        "': expected KEY=VALUE (e.g. gyro.N=6e-5)");
        const std::string_view key = trim(token.substr(0, eq));
        double value = 0;
        if (protocol::parse_double(trim(token.substr(eq + 1)), value) != protocol::NumberStatus::Ok)
            throw std::invalid_argument("noise override '" + std::string(token) +
                                        "': the value is not a number");
        if (key == "roll_deg") {
            m.roll_rad = value * kDeg;
        } else if (key == "pitch_deg") {
            m.pitch_rad = value * kDeg;
        } else if (key == "yaw_deg") {
            m.yaw_rad = value * kDeg;
        } else if (key == "temp") {
            m.temperature_C = value;
        } else if (key == "temp_drift") {
            m.temperature_drift_C_per_h = value;
        } else if (key == "warmup") {
            m.temperature_warmup_C = value;
        } else if (key == "warmup_tau") {
            if (!(value > 0))
                throw std::invalid_argument("noise override '" + std::string(token) +
                                            "': warmup_tau must be > 0 s");
            m.temperature_warmup_tau_s = value;
        } else if (key == "tumble") {
            if (value < 0)
                throw std::invalid_argument("noise override '" + std::string(token) +
                                            "': tumble is a rate >= 0 deg/s");
            m.tumble_deg_s = value;
        } else if (key == "poses") {
            if (value < 0 || value > 1000 || value != std::floor(value))
                throw std::invalid_argument("noise override '" + std::string(token) +
                                            "': poses is a count 0-1000");
            m.poses = static_cast<int>(value);
        } else if (key == "poses_first" || key == "pose_hold" || key == "pose_move") {
            if (!(value > 0))
                throw std::invalid_argument("noise override '" + std::string(token) +
                                            "': a duration > 0 s");
            (key == "poses_first" ? m.poses_first_s
             : key == "pose_hold" ? m.pose_hold_s
                                  : m.pose_move_s) = value;
        } else if ((key.starts_with("accel_m_") || key.starts_with("gyro_m_")) &&
                   key.size() == (key[0] == 'a' ? 10u : 9u) && key[key.size() - 2] >= 'x' &&
                   key[key.size() - 2] <= 'z' && key.back() >= 'x' && key.back() <= 'z') {
            auto& mat = key[0] == 'a' ? m.accel_matrix : m.gyro_matrix;
            mat(key[key.size() - 2] - 'x', key.back() - 'x') = value;
        } else if (key.size() == 9 && key.starts_with("hard_") && key.ends_with("_uT") &&
                   key[5] >= 'x' && key[5] <= 'z') {
            m.mag_hard_iron_T[key[5] - 'x'] = value * 1e-6;
        } else if (key.size() == 7 && key.starts_with("soft_") && key[5] >= 'x' && key[5] <= 'z' &&
                   key[6] >= 'x' && key[6] <= 'z') {
            const int r = key[5] - 'x', c = key[6] - 'x';
            m.mag_soft_iron(r, c) = value;
            m.mag_soft_iron(c, r) = value;
        } else if (key == "field_n" || key == "field_e" || key == "field_d") {
            m.earth_field_ned_T[key == "field_n" ? 0 : key == "field_e" ? 1 : 2] = value;
        } else {
            const auto dot = key.find('.');
            if (dot == std::string_view::npos)
                throw std::invalid_argument(
                    "noise override '" + std::string(token) +
                    "': unknown key (expected SENSOR.TERM, roll_deg, pitch_deg, yaw_deg, temp, "
                    "temp_drift, warmup, warmup_tau, tumble, poses, pose_hold, pose_move, "
                    "poses_first, hard_x_uT, soft_xy, accel_m_xy, gyro_m_xy, field_n, field_e "
                    "or field_d)");
            std::string_view sensor = key.substr(0, dot);
            const std::string_view term = key.substr(dot + 1);
            int axis = -1;
            if (sensor.size() > 2 && sensor[sensor.size() - 2] == '_') {
                const char c = sensor.back();
                if (c >= 'x' && c <= 'z') {
                    axis = c - 'x';
                    sensor.remove_suffix(2);
                }
            }
            std::array<AxisNoise, 3>* axes = sensor == "gyro"    ? &m.gyro
                                             : sensor == "accel" ? &m.accel
                                             : sensor == "mag"   ? &m.mag
                                                                 : nullptr;
            if (!axes || !axis_term((*axes)[0], term))
                throw std::invalid_argument("noise override '" + std::string(token) +
                                            "': expected gyro|accel|mag[_x|_y|_z].N|B|K|Q|bias|tc");
            if (term != "bias" && term != "tc" && term != "tempco" && value < 0)
                throw std::invalid_argument("noise override '" + std::string(token) +
                                            "': a noise term cannot be negative");
            for (int i = 0; i < 3; ++i)
                if (axis < 0 || axis == i)
                    *axis_term((*axes)[static_cast<std::size_t>(i)], term) = value;
        }
        if (comma >= spec.size()) break;
    }
}

}  // namespace imuwb::sim
