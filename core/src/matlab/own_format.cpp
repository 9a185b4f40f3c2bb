// The layout write_mat writes, read back exactly (mat_file.hpp).
#include <algorithm>

#include "matlab/reader.hpp"

namespace imuwb::matlab::detail {
namespace {

const matvar_t* get(const Fields& f, const std::string& name) {
    for (const auto& [n, v] : f)
        if (n == name) return v;
    return nullptr;
}

Fields subfields(const matvar_t* v, const std::string& where) {
    return struct_fields(v, where);
}

session::Quantity parse_quantity(const std::string& s) {
    using Q = session::Quantity;
    for (Q q : {Q::AngularRate, Q::SpecificForce, Q::MagneticField, Q::Angle, Q::LinearAccel,
                Q::Temperature, Q::Pressure, Q::Other})
        if (s == session::to_string(q)) return q;
    return Q::Other;
}

const char* const kReserved[] = {
    "format",        "format_version",  "time_s",        "names",        "units",
    "quantities",    "source_path",     "rate_hz",       "device_model", "device_hardware_revision",
    "device_serial", "device_firmware", "metadata_json", "report_json"};

}  // namespace

bool is_imuwb_struct(const Fields& fields) {
    return to_string(get(fields, "format")) == "imu-workbench session";
}

void read_imuwb_struct(const Fields& fields, const std::string& where, const ReadOptions& options,
                       ReadResult& out) {
    (void)options;
    auto& s = out.session;
    out.layout_kind = "imu-workbench";
    const matvar_t* tv = get(fields, "time_s");
    if (!tv) throw MatError(where + ": imu-workbench struct without time_s");
    s.time_s = to_doubles(tv, where + ".time_s");
    const std::size_t rows = s.time_s.size();
    const Fields names = subfields(get(fields, "names"), where + ".names");
    const Fields units = subfields(get(fields, "units"), where + ".units");
    const Fields quantities = subfields(get(fields, "quantities"), where + ".quantities");
    for (const auto& [n, v] : fields) {
        if (std::find(std::begin(kReserved), std::end(kReserved), n) != std::end(kReserved))
            continue;
        if (!is_numeric(v)) continue;
        session::Channel c;
        c.values = to_doubles(v, where + "." + n);
        if (c.values.size() != rows)
            throw MatError(where + "." + n + ": " + std::to_string(c.values.size()) +
                           " values for " + std::to_string(rows) + " samples");
        c.name = to_string(get(names, n));
        if (c.name.empty()) c.name = n;
        c.quantity = parse_quantity(to_string(get(quantities, n)));
        c.unit = to_string(get(units, n));
        s.channels.push_back(std::move(c));
    }
    s.device.model = to_string(get(fields, "device_model"));
    s.device.hardware_revision = to_string(get(fields, "device_hardware_revision"));
    s.device.serial = to_string(get(fields, "device_serial"));
    s.device.firmware = to_string(get(fields, "device_firmware"));
    if (const matvar_t* r = get(fields, "rate_hz"); r && is_numeric(r)) {
        const auto d = to_doubles(r, where + ".rate_hz");
        if (!d.empty()) s.rate_hz = d[0];
    }
    const nlohmann::json matlab_info = s.metadata.value("matlab", nlohmann::json::object());
    const std::string mj = to_string(get(fields, "metadata_json"));
    if (!mj.empty()) {
        auto parsed = nlohmann::json::parse(mj, nullptr, false);
        if (parsed.is_discarded() || !parsed.is_object())
            s.report.warnings.push_back(where + ".metadata_json: not a JSON object (kept as text)");
        else
            s.metadata = std::move(parsed);
        if (!s.metadata.is_object()) s.metadata = nlohmann::json::object();
        if (parsed.is_discarded()) s.metadata["metadata_json_text"] = mj;
    }
    s.metadata["matlab"] = matlab_info;
    const std::string rj = to_string(get(fields, "report_json"));
    if (!rj.empty()) {
        auto parsed = nlohmann::json::parse(rj, nullptr, false);
        if (!parsed.is_discarded()) s.metadata["matlab"]["original_report"] = parsed;
    }
    s.metadata["matlab"]["original_source_path"] = to_string(get(fields, "source_path"));
    auto& rep = s.report;
    rep.loader = "matlab";
    rep.clock = "file-time-column";
    rep.lines_total = rep.lines_good = rows;
    for (std::size_t i = 1; i < rows; ++i) {
        const double dt = s.time_s[i] - s.time_s[i - 1];
        if (dt == 0)
            ++rep.duplicates;
        else if (dt < 0)
            ++rep.non_monotonic;
        else if (s.rate_hz > 0 && dt > 1.5 / s.rate_hz)
            ++rep.gaps;
    }
}

}  // namespace imuwb::matlab::detail
