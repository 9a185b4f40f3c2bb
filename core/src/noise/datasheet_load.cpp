// Loading datasheet profiles (datasheet.hpp).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>

#include "imuwb/noise/datasheet.hpp"

#include "imuwb/common/data_dir.hpp"
#include "imuwb/noise/units.hpp"

namespace imuwb::noise {
namespace {

std::string lower(std::string_view s) {
    std::string r(s);
    for (auto& c : r)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return r;
}

class Reader {
  public:
    explicit Reader(std::string origin) : origin_(std::move(origin)) {}

    [[noreturn]] void fail(const std::string& path, const std::string& what) const {
        throw DatasheetError(origin_ + ": " + (path.empty() ? "/" : path) + ": " + what);
    }
    const nlohmann::json& member(const nlohmann::json& obj, const std::string& path,
                                 const char* key) const {
        if (!obj.is_object()) fail(path, "expected an object");
        const auto it = obj.find(key);
        if (it == obj.end()) fail(path + "/" + key, "missing (required)");
        return *it;
    }
    std::string string(const nlohmann::json& obj, const std::string& path, const char* key,
                       bool required, std::string fallback = {}) const {
        if (!obj.contains(key)) {
            if (required) fail(path + "/" + key, "missing (required)");
            return fallback;
        }
        const auto& v = obj.at(key);
        if (!v.is_string()) fail(path + "/" + key, "expected a string");
        return v.get<std::string>();
    }
    bool boolean(const nlohmann::json& obj, const std::string& path, const char* key,
                 bool fallback) const {
        if (!obj.contains(key)) return fallback;
        const auto& v = obj.at(key);
        if (!v.is_boolean()) fail(path + "/" + key, "expected true or false");
        return v.get<bool>();
    }
    double number(const nlohmann::json& obj, const std::string& path, const char* key) const {
        const auto& v = member(obj, path, key);
        if (!v.is_number()) fail(path + "/" + key, "expected a number");
        const double d = v.get<double>();
        if (!std::isfinite(d) || d < 0) fail(path + "/" + key, "expected a finite number >= 0");
        return d;
    }
    std::vector<std::string> strings(const nlohmann::json& obj, const std::string& path,
                                     const char* key) const {
        std::vector<std::string> out;
        if (!obj.contains(key)) return out;
        const auto& v = obj.at(key);
        if (!v.is_array()) fail(path + "/" + key, "expected an array of strings");
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (!v[i].is_string())
                fail(path + "/" + key + "/" + std::to_string(i), "expected a string");
            out.push_back(v[i].get<std::string>());
        }
        return out;
    }

  private:
    std::string origin_;
};

SensorQuantity parse_quantity(const Reader& rd, const std::string& path, const std::string& q) {
    if (q == "angular_rate") return SensorQuantity::AngularRate;
    if (q == "specific_force") return SensorQuantity::SpecificForce;
    if (q == "magnetic_field") return SensorQuantity::MagneticField;
    rd.fail(path, "unknown quantity \"" + q +
                      "\" (expected angular_rate, specific_force or magnetic_field)");
}

SpecParameter parse_parameter(const Reader& rd, const std::string& path, const std::string& p) {
    static const std::pair<const char*, SpecParameter> names[] = {
        {"quantization", SpecParameter::Quantization},
        {"noise_density", SpecParameter::NoiseDensity},
        {"random_walk", SpecParameter::NoiseDensity},
        {"bias_instability", SpecParameter::BiasInstability},
        {"rate_random_walk", SpecParameter::RateRandomWalk},
        {"bias_random_walk", SpecParameter::RateRandomWalk},
        {"rate_ramp", SpecParameter::RateRamp},
        {"range", SpecParameter::Range},
        {"resolution", SpecParameter::Resolution},
        {"bandwidth", SpecParameter::Bandwidth},
    };
    for (const auto& [n, v] : names)
        if (p == n) return v;
    rd.fail(path, "unknown parameter \"" + p +
                      "\" (expected quantization, noise_density, random_walk, bias_instability, "
                      "rate_random_walk, bias_random_walk, rate_ramp, range, resolution or "
                      "bandwidth)");
}

// The SI unit a spec must convert to.
std::string expected_unit(SpecParameter p, SensorQuantity q) {
    switch (p) {
        case SpecParameter::Quantization:
            return si_unit(Term::Quantization, q);
        case SpecParameter::NoiseDensity:
            return si_unit(Term::RandomWalk, q);
        case SpecParameter::BiasInstability:
        case SpecParameter::Range:
        case SpecParameter::Resolution:
            return si_unit(Term::BiasInstability, q);
        case SpecParameter::RateRandomWalk:
            return si_unit(Term::RateRandomWalk, q);
        case SpecParameter::RateRamp:
            return si_unit(Term::RateRamp, q);
        case SpecParameter::Bandwidth:
            return "Hz";
    }
    return "";
}

}  // namespace

const char* to_string(SpecParameter p) noexcept {
    switch (p) {
        case SpecParameter::Quantization:
            return "quantization";
        case SpecParameter::NoiseDensity:
            return "noise_density";
        case SpecParameter::BiasInstability:
            return "bias_instability";
        case SpecParameter::RateRandomWalk:
            return "rate_random_walk";
        case SpecParameter::RateRamp:
            return "rate_ramp";
        case SpecParameter::Range:
            return "range";
        case SpecParameter::Resolution:
            return "resolution";
        case SpecParameter::Bandwidth:
            return "bandwidth";
    }
    return "?";
}

const SensorSpec* Datasheet::sensor(std::string_view name) const noexcept {
    for (const auto& s : sensors)
        if (s.name == name) return &s;
    return nullptr;
}

const SensorSpec* Datasheet::sensor_for_channel(std::string_view channel) const noexcept {
    for (const auto& s : sensors)
        for (const auto& c : s.channels)
            if (c == channel) return &s;
    return nullptr;
}

Datasheet parse_datasheet(const nlohmann::json& j, const std::string& origin) {
    const Reader rd(origin);
    if (!j.is_object()) rd.fail("", "expected a JSON object at the top level");
    Datasheet d;
    const std::string schema = rd.string(j, "", "schema", true);
    if (schema != "imuwb-datasheet/1")
        rd.fail("/schema", "unsupported schema \"" + schema + "\" (expected imuwb-datasheet/1)");
    d.model = rd.string(j, "", "model", true);
    if (d.model.empty()) rd.fail("/model", "must not be empty");
    d.vendor = rd.string(j, "", "vendor", false);
    d.description = rd.string(j, "", "description", false);
    d.notes = rd.strings(j, "", "notes");
    const auto& sensors = rd.member(j, "", "sensors");
    if (!sensors.is_object()) rd.fail("/sensors", "expected an object of sensors");
    for (const auto& [name, s] : sensors.items()) {
        const std::string sp = "/sensors/" + name;
        if (!s.is_object()) rd.fail(sp, "expected an object");
        SensorSpec sensor;
        sensor.name = name;
        sensor.quantity = parse_quantity(rd, sp + "/quantity", rd.string(s, sp, "quantity", true));
        sensor.channels = rd.strings(s, sp, "channels");
        const auto& specs = rd.member(s, sp, "specs");
        if (!specs.is_array()) rd.fail(sp + "/specs", "expected an array");
        for (std::size_t i = 0; i < specs.size(); ++i) {
            const std::string ep = sp + "/specs/" + std::to_string(i);
            const auto& e = specs[i];
            if (!e.is_object()) rd.fail(ep, "expected an object");
            SpecEntry entry;
            entry.json_path = ep;
            entry.parameter =
                parse_parameter(rd, ep + "/parameter", rd.string(e, ep, "parameter", true));
            entry.value = rd.number(e, ep, "value");
            entry.unit = rd.string(e, ep, "unit", true);
            const std::string expected = expected_unit(entry.parameter, sensor.quantity);
            try {
                const Unit u = Unit::parse(entry.unit);
                if (!u.compatible(Unit::parse(expected)))
                    rd.fail(ep + "/unit", "\"" + entry.unit + "\" is not a unit of " +
                                              to_string(entry.parameter) + " for " +
                                              to_string(sensor.quantity) +
                                              " (expected one that converts to " + expected + ")");
            } catch (const UnitError& ue) {
                rd.fail(ep + "/unit", ue.what());
            }
            const std::string limit = rd.string(e, ep, "limit", false, "typical");
            if (limit == "max")
                entry.limit = SpecLimit::Max;
            else if (limit == "typical")
                entry.limit = SpecLimit::Typical;
            else
                rd.fail(ep + "/limit", "expected \"max\" or \"typical\", got \"" + limit + "\"");
            const std::string conv = rd.string(e, ep, "convention", false, "allan_minimum");
            if (conv == "allan_minimum")
                entry.sigma_min_convention = true;
            else if (conv == "ieee_b")
                entry.sigma_min_convention = false;
            else
                rd.fail(ep + "/convention",
                        "expected \"allan_minimum\" or \"ieee_b\", got \"" + conv + "\"");
            entry.compare = rd.boolean(e, ep, "compare", true);
            entry.verified = rd.boolean(e, ep, "verified", false);
            entry.source = rd.string(e, ep, "source", true);
            entry.note = rd.string(e, ep, "note", false);
            sensor.specs.push_back(std::move(entry));
        }
        d.sensors.push_back(std::move(sensor));
    }
    return d;
}

Datasheet load_datasheet(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw DatasheetError(file.string() + ": cannot open the file");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
        throw DatasheetError(file.string() + ": not valid JSON (byte " + std::to_string(e.byte) +
                             "): " + e.what());
    }
    Datasheet d = parse_datasheet(j, file.string());
    d.file = file;
    return d;
}

const Datasheet* DatasheetLibrary::find(std::string_view model) const noexcept {
    // Case and punctuation do not matter ("vn100" finds "VN-100"); the file's stem works too.
    auto key = [](std::string_view text) {
        std::string k;
        for (char c : text)
            if (std::isalnum(static_cast<unsigned char>(c)))
                k.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
        return k;
    };
    const std::string m = key(model);
    for (const auto& s : sheets)
        if (lower(s.model) == lower(model)) return &s;
    for (const auto& s : sheets)
        if (key(s.model) == m || key(s.file.stem().string()) == m) return &s;
    return nullptr;
}

DatasheetLibrary load_datasheets(const std::vector<std::filesystem::path>& dirs) {
    DatasheetLibrary lib;
    for (const auto& dir : dirs) {
        std::error_code ec;
        if (!std::filesystem::is_directory(dir, ec)) continue;
        lib.searched.push_back(dir);
        std::vector<std::filesystem::path> files;
        for (const auto& e : std::filesystem::directory_iterator(dir, ec))
            if (e.is_regular_file(ec) && e.path().extension() == ".json") files.push_back(e.path());
        std::sort(files.begin(), files.end());
        for (const auto& f : files) {
            try {
                Datasheet d = load_datasheet(f);
                const std::string m = lower(d.model);
                auto it = std::find_if(lib.sheets.begin(), lib.sheets.end(),
                                       [&m](const Datasheet& s) { return lower(s.model) == m; });
                if (it != lib.sheets.end())
                    *it = std::move(d);
                else
                    lib.sheets.push_back(std::move(d));
            } catch (const std::exception& e) {
                lib.errors.emplace_back(e.what());
            }
        }
    }
    return lib;
}

std::vector<std::filesystem::path> default_datasheet_dirs(const std::filesystem::path& exe_dir) {
    std::vector<std::filesystem::path> dirs;
    const std::filesystem::path rel = std::filesystem::path("imu-workbench") / "datasheets";
    dirs.push_back(data_dir(exe_dir) / "datasheets");
    if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg) {
        dirs.push_back(std::filesystem::path(xdg) / rel);
    } else if (const char* home = std::getenv("HOME"); home && *home) {
        dirs.push_back(std::filesystem::path(home) / ".config" / rel);
    }
    if (const char* extra = std::getenv("IMUWB_DATASHEET_PATH"); extra && *extra) {
        std::string s = extra;
        std::size_t b = 0;
        while (b <= s.size()) {
            const std::size_t e = std::min(s.find(':', b), s.size());
            if (e > b) dirs.emplace_back(s.substr(b, e - b));
            b = e + 1;
        }
    }
    // Drop duplicates (keep the last, highest-priority occurrence).
    std::vector<std::filesystem::path> out;
    std::set<std::string> seen;
    for (auto it = dirs.rbegin(); it != dirs.rend(); ++it) {
        std::error_code ec;
        const auto key = std::filesystem::weakly_canonical(*it, ec).string();
        if (seen.insert(key).second) out.insert(out.begin(), *it);
    }
    return out;
}

}  // namespace imuwb::noise
