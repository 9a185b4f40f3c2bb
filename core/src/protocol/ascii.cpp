#include "imuwb/protocol/ascii.hpp"

#include <array>
#include <cstring>
#include <numbers>

#include "imuwb/protocol/line.hpp"
#include "imuwb/protocol/number.hpp"
#include "si_units.hpp"

namespace imuwb::protocol {
namespace {

using namespace si;

// One group of consecutive fields of a message and where it goes in Sample.
enum class Slot : std::uint8_t {
    Ypr,
    Quat,
    Mag,
    Accel,
    Gyro,
    LinBody,
    LinNed,
    Temp,
    Pres,
    Dt,
    DTheta,
    DVel
};

struct Layout {
    MessageKind kind;
    const char* code;
    int reg;  // register whose read reply carries the same fields
    std::array<Slot, 5> slots;
    std::uint8_t nslots;
};

constexpr std::array<Layout, 12> kLayouts = {{
    {MessageKind::YPR, "YPR", 8, {Slot::Ypr}, 1},
    {MessageKind::QTN, "QTN", 9, {Slot::Quat}, 1},
    {MessageKind::QMR, "QMR", 15, {Slot::Quat, Slot::Mag, Slot::Accel, Slot::Gyro}, 4},
    {MessageKind::MAG, "MAG", 17, {Slot::Mag}, 1},
    {MessageKind::ACC, "ACC", 18, {Slot::Accel}, 1},
    {MessageKind::GYR, "GYR", 19, {Slot::Gyro}, 1},
    {MessageKind::MAR, "MAR", 20, {Slot::Mag, Slot::Accel, Slot::Gyro}, 3},
    {MessageKind::YMR, "YMR", 27, {Slot::Ypr, Slot::Mag, Slot::Accel, Slot::Gyro}, 4},
    {MessageKind::YBA, "YBA", 239, {Slot::Ypr, Slot::LinBody, Slot::Gyro}, 3},
    {MessageKind::YIA, "YIA", 240, {Slot::Ypr, Slot::LinNed, Slot::Gyro}, 3},
    {MessageKind::IMU, "IMU", 54, {Slot::Mag, Slot::Accel, Slot::Gyro, Slot::Temp, Slot::Pres}, 5},
    {MessageKind::DTV, "DTV", 80, {Slot::Dt, Slot::DTheta, Slot::DVel}, 3},
}};

constexpr std::size_t slot_width(Slot s) noexcept {
    switch (s) {
        case Slot::Quat:
            return 4;
        case Slot::Temp:
        case Slot::Pres:
        case Slot::Dt:
            return 1;
        default:
            return 3;
    }
}

constexpr std::size_t layout_fields(const Layout& l) noexcept {
    std::size_t n = 0;
    for (std::size_t i = 0; i < l.nslots; ++i)
        n += slot_width(l.slots[i]);
    return n;
}

// Names of the individual fields, for error messages.
const char* field_name(Slot s, std::size_t i) noexcept {
    static constexpr const char* kYpr[] = {"yaw", "pitch", "roll"};
    static constexpr const char* kQuat[] = {"quaternion x", "quaternion y", "quaternion z",
                                            "quaternion w"};
    static constexpr const char* kMag[] = {"mag x", "mag y", "mag z"};
    static constexpr const char* kAcc[] = {"accel x", "accel y", "accel z"};
    static constexpr const char* kGyr[] = {"gyro x", "gyro y", "gyro z"};
    static constexpr const char* kLinB[] = {"linear accel x", "linear accel y", "linear accel z"};
    static constexpr const char* kLinN[] = {"linear accel north", "linear accel east",
                                            "linear accel down"};
    static constexpr const char* kDth[] = {"delta theta x", "delta theta y", "delta theta z"};
    static constexpr const char* kDv[] = {"delta velocity x", "delta velocity y",
                                          "delta velocity z"};
    switch (s) {
        case Slot::Ypr:
            return kYpr[i];
        case Slot::Quat:
            return kQuat[i];
        case Slot::Mag:
            return kMag[i];
        case Slot::Accel:
            return kAcc[i];
        case Slot::Gyro:
            return kGyr[i];
        case Slot::LinBody:
            return kLinB[i];
        case Slot::LinNed:
            return kLinN[i];
        case Slot::Temp:
            return "temperature";
        case Slot::Pres:
            return "pressure";
        case Slot::Dt:
            return "delta time";
        case Slot::DTheta:
            return kDth[i];
        case Slot::DVel:
            return kDv[i];
    }
    return "?";
}

const Layout* find_layout(MessageKind kind) noexcept {
    for (const Layout& l : kLayouts)
        if (l.kind == kind) return &l;
    return nullptr;
}

const Layout* find_layout(std::string_view code) noexcept {
    if (code.size() != 3) return nullptr;
    // Three bytes compared in place (once or twice per line: no library call for them).
    for (const Layout& l : kLayouts)
        if (l.code[0] == code[0] && l.code[1] == code[1] && l.code[2] == code[2]) return &l;
    return nullptr;
}

constexpr std::size_t kMaxTokens = 16;  // 13 data fields (QMR) + S + T, plus one to detect excess

// Sample's members as they are laid out: a member added to Sample changes its size and stops
// the build here until reset_keep_raw resets it too.
struct SampleLayout {
    MessageKind kind;
    std::uint32_t fields;
    Eigen::Vector3d ypr_rad;
    Eigen::Quaterniond quat;
    Eigen::Vector3d mag_T, accel, gyro, lin_accel, delta_theta, delta_vel;
    double dt, temperature_C, pressure_Pa;
    std::uint16_t status;
    std::uint64_t count, time_startup_ns;
    std::string raw;
};
static_assert(sizeof(Sample) == sizeof(SampleLayout),
              "Sample has a new member: reset it in reset_keep_raw");

// Resets every member except `raw`, whose capacity is kept (emptied): as `out = Sample{}`, member
// by member (once per parsed line, so without building and moving a whole Sample).
void reset_keep_raw(Sample& out) {
    out.kind = MessageKind::Unknown;
    out.fields = 0;
    out.ypr_rad.setZero();
    out.quat.setIdentity();
    out.mag_T.setZero();
    out.accel.setZero();
    out.gyro.setZero();
    out.lin_accel.setZero();
    out.delta_theta.setZero();
    out.delta_vel.setZero();
    out.dt = 0.0;
    out.temperature_C = 0.0;
    out.pressure_Pa = 0.0;
    out.status = 0;
    out.count = 0;
    out.time_startup_ns = 0;
    out.raw.clear();
}

void set_error(std::string* error, std::string msg) {
    if (error) *error = std::move(msg);
}

std::string quoted(std::string_view s) {
    std::string q = "'";
    q.append(s.substr(0, 40));
    if (s.size() > 40) q.append("...");
    q.push_back('\'');
    return q;
}

bool is_hex(char c) noexcept {
    return (c >= '0' && c <= '9') || (c >= 'A' && c <= 'F') || (c >= 'a' && c <= 'f');
}

// Parses the optional trailing ",Sxxxx" / ",Tnnnn" token.
bool parse_trailer(std::string_view tok, std::size_t index, Sample& out, std::string* error) {
    if (tok[0] == 'S') {
        if (out.has(field::Status)) {
            set_error(error, "field " + std::to_string(index) + ": second status (S) field");
            return false;
        }
        const std::string_view digits = tok.substr(1);
        bool ok = digits.size() == 4;
        for (char c : digits)
            ok = ok && is_hex(c);
        std::uint64_t v = 0;
        if (!ok || parse_uint(digits, v, 16) != NumberStatus::Ok) {
            set_error(error, "field " + std::to_string(index) +
                                 ": expected status 'S' + 4 hex digits, got " + quoted(tok));
            return false;
        }
        out.status = static_cast<std::uint16_t>(v);
        out.fields |= field::Status;
        return true;
    }
    if (out.has(field::Count)) {
        set_error(error, "field " + std::to_string(index) + ": second count (T) field");
        return false;
    }
    std::uint64_t v = 0;
    const std::string_view digits = tok.substr(1);
    const NumberStatus s = (!digits.empty() && digits[0] >= '0' && digits[0] <= '9')
                               ? parse_uint(digits, v, 10)
                               : NumberStatus::Syntax;
    if (s != NumberStatus::Ok) {
        set_error(error, "field " + std::to_string(index) +
                             ": expected count 'T' + decimal digits, got " + quoted(tok) + " (" +
                             to_string(s) + ")");
        return false;
    }
    out.count = v;
    out.fields |= field::Count;
    return true;
}

void store(Slot s, const double* v, Sample& out) {
    switch (s) {
        case Slot::Ypr:
            out.ypr_rad = Eigen::Vector3d(v[0], v[1], v[2]) * kDegToRad;
            out.fields |= field::Ypr;
            break;
        case Slot::Quat:
            out.quat = Eigen::Quaterniond(v[3], v[0], v[1], v[2]);  // sent x, y, z, w
            out.fields |= field::Quaternion;
            break;
        case Slot::Mag:
            out.mag_T = Eigen::Vector3d(v[0], v[1], v[2]) * kGaussToTesla;
            out.fields |= field::Mag;
            break;
        case Slot::Accel:
            out.accel = Eigen::Vector3d(v[0], v[1], v[2]);
            out.fields |= field::Accel;
            break;
        case Slot::Gyro:
            out.gyro = Eigen::Vector3d(v[0], v[1], v[2]);
            out.fields |= field::Gyro;
            break;
        case Slot::LinBody:
            out.lin_accel = Eigen::Vector3d(v[0], v[1], v[2]);
            out.fields |= field::LinearAccelBody;
            break;
        case Slot::LinNed:
            out.lin_accel = Eigen::Vector3d(v[0], v[1], v[2]);
            out.fields |= field::LinearAccelNed;
            break;
        case Slot::Temp:
            out.temperature_C = v[0];
            out.fields |= field::Temperature;
            break;
        case Slot::Pres:
            out.pressure_Pa = v[0] * kKpaToPa;
            out.fields |= field::Pressure;
            break;
        case Slot::Dt:
            out.dt = v[0];
            break;
        case Slot::DTheta:
            out.delta_theta = Eigen::Vector3d(v[0], v[1], v[2]) * kDegToRad;
            out.fields |= field::DeltaTheta;
            break;
        case Slot::DVel:
            out.delta_vel = Eigen::Vector3d(v[0], v[1], v[2]);
            out.fields |= field::DeltaVelocity;
            break;
    }
}

// Attitude in both forms, the IMU flag and the kind.
void finalize(const Layout& layout, Sample& out) {
    // Attitude in both forms.
    if (out.has(field::Ypr) && !out.has(field::Quaternion)) {
        out.quat = quat_from_ypr(out.ypr_rad);
        out.fields |= field::Quaternion | field::QuaternionDerived;
    } else if (out.has(field::Quaternion) && !out.has(field::Ypr)) {
        out.ypr_rad = ypr_from_quat(out.quat);
        out.fields |= field::Ypr;
    }
    if (layout.kind == MessageKind::IMU) out.fields |= field::Uncompensated;
    out.kind = layout.kind;
}

// Fields of `text` (comma separated) for `layout`; `out` is already reset. The general path:
// tokenises first, so that errors can name the field and count.
bool parse_fields_checked(const Layout& layout, std::string_view text, Sample& out,
                          std::string* error) {
    std::array<std::string_view, kMaxTokens> tok;
    std::size_t n = 0;
    std::size_t pos = 0;
    while (true) {
        const std::size_t comma = text.find(',', pos);
        const bool last = comma == std::string_view::npos;
        const std::size_t end = last ? text.size() : comma;
        if (n == kMaxTokens) {
            set_error(error, std::string("VN") + layout.code + ": more than " +
                                 std::to_string(kMaxTokens - 1) + " fields");
            return false;
        }
        tok[n++] = text.substr(pos, end - pos);
        if (last) break;
        pos = end + 1;
    }

    const std::size_t want = layout_fields(layout);
    // Up to two trailing S/T tokens (they start with a letter, data fields never do).
    std::size_t data = n;
    while (data > 0 && n - data < 2 && !tok[data - 1].empty() &&
           (tok[data - 1][0] == 'S' || tok[data - 1][0] == 'T'))
        --data;
    if (data != want) {
        set_error(error, std::string("VN") + layout.code + ": expected " + std::to_string(want) +
                             " data fields (plus optional S and T), got " + std::to_string(data));
        return false;
    }

    std::size_t k = 0;
    for (std::size_t si = 0; si < layout.nslots; ++si) {
        const Slot s = layout.slots[si];
        double v[4] = {0, 0, 0, 0};
        for (std::size_t j = 0; j < slot_width(s); ++j, ++k) {
            const NumberStatus st = parse_double(tok[k], v[j]);
            if (st != NumberStatus::Ok) {
                set_error(error, "field " + std::to_string(k + 1) + " (" + field_name(s, j) +
                                     "): expected a decimal number, got " + quoted(tok[k]) + " (" +
                                     to_string(st) + ")");
                return false;
            }
        }
        store(s, v, out);
    }
    for (std::size_t i = data; i < n; ++i)
        if (!parse_trailer(tok[i], i + 1, out, error)) return false;

    finalize(layout, out);
    return true;
}

// The fields text copied with 32 NUL bytes after it, so that scan_decimal can read whole
// words past the last number (its 16-byte window wants 25 readable bytes). A NUL stops every
// part of a number as the end of the text does, so scanning [p, padded) stops where scanning
// [p, end) would, with the same value; a number of the text ends at `end` or at a ','.
// Longer texts (register replies of any length) are used in place, without padding.
struct PaddedFields {
    explicit PaddedFields(std::string_view text) noexcept {
        if (text.size() <= kMaxLineLength) {
            // (an empty view may hold a null pointer, which memcpy may not be given)
            if (!text.empty()) std::memcpy(buf.data(), text.data(), text.size());
            std::memset(buf.data() + text.size(), 0, kPad);
            begin = buf.data();
            end = begin + text.size();
            padded = end + kPad;
        } else {
            begin = text.data();
            end = begin + text.size();
            padded = end;
        }
    }
    static constexpr std::size_t kPad = 32;
    std::array<char, kMaxLineLength + kPad> buf;
    const char* begin;
    const char* end;
    const char* padded;
};

// scan_plain_decimal(p, f.end, out), reading up to f.padded.
const char* plain_decimal(const char* p, const PaddedFields& f, double& out) noexcept {
    double v = 0.0;
    const char* stop = scan_decimal(p, f.padded, v);
    if (!stop || (stop != f.end && *stop != ',')) return nullptr;
    out = v;
    return stop;
}

// The optional ",Sxxxx" / ",Tnnnn" trailers after the fields, at most two (the fast paths).
bool fast_trailers(const char* p, const char* end, Sample& out) {
    for (int trailers = 0; p != end; ++trailers) {
        if (trailers == 2 || *p != ',') return false;
        ++p;
        const void* hit = std::memchr(p, ',', static_cast<std::size_t>(end - p));
        const char* stop = hit ? static_cast<const char*>(hit) : end;
        const std::string_view tok(p, static_cast<std::size_t>(stop - p));
        if (tok.empty() || (tok[0] != 'S' && tok[0] != 'T')) return false;
        if (!parse_trailer(tok, 0, out, nullptr)) return false;
        p = stop;
    }
    return true;
}

// The fast path for well-formed lines: one pass, plain decimals, no tokenising. Returns false
// on anything unusual (the caller then resets and runs parse_fields_checked for the verdict).
bool parse_fields_fast(const Layout& layout, std::string_view text, Sample& out) {
    const PaddedFields f(text);
    const char* p = f.begin;
    const char* const end = f.end;
    bool first = true;
    for (std::size_t si = 0; si < layout.nslots; ++si) {
        const Slot s = layout.slots[si];
        double v[4] = {0, 0, 0, 0};
        for (std::size_t j = 0; j < slot_width(s); ++j) {
            if (!first) {
                if (p == end || *p != ',') return false;
                ++p;
            }
            first = false;
            p = plain_decimal(p, f, v[j]);
            if (!p) return false;
        }
        store(s, v, out);
    }
    if (!fast_trailers(p, end, out)) return false;
    finalize(layout, out);
    return true;
}

// parse_fields_fast's verdict without the values: the same numbers and trailers checked, nothing
// stored, converted or derived (no attitude conversion). Only out.fields, status and count are
// touched (by parse_trailer, which needs the S/T bits).
bool fields_ok_fast(const Layout& layout, std::string_view text, Sample& out) {
    out.fields = 0;
    const PaddedFields f(text);
    const char* p = f.begin;
    const char* const end = f.end;
    const std::size_t want = layout_fields(layout);
    for (std::size_t k = 0; k < want; ++k) {
        if (k != 0) {
            if (p == end || *p != ',') return false;
            ++p;
        }
        p = check_decimal(p, f.padded);
        if (!p || (p != end && *p != ',')) return false;
    }
    if (!fast_trailers(p, end, out)) return false;
    return true;
}

bool parse_fields(const Layout& layout, std::string_view text, Sample& out, std::string* error) {
    if (parse_fields_fast(layout, text, out)) return true;
    reset_keep_raw(out);
    return parse_fields_checked(layout, text, out, error);
}

}  // namespace

MessageKind kind_from_code(std::string_view code) noexcept {
    const Layout* l = find_layout(code);
    return l ? l->kind : MessageKind::Unknown;
}

bool is_async_data_code(std::string_view code) noexcept {
    return find_layout(code) != nullptr;
}

std::string_view code_of(MessageKind kind) noexcept {
    const Layout* l = find_layout(kind);
    return l ? std::string_view(l->code, 3) : std::string_view();
}

std::size_t data_field_count(MessageKind kind) noexcept {
    const Layout* l = find_layout(kind);
    return l ? layout_fields(*l) : 0;
}

int register_of(MessageKind kind) noexcept {
    const Layout* l = find_layout(kind);
    return l ? l->reg : -1;
}

bool parse_ascii_fields(MessageKind kind, std::string_view fields, Sample& out,
                        std::string* error) {
    reset_keep_raw(out);
    const Layout* l = find_layout(kind);
    if (!l) {
        set_error(error, std::string("no ASCII field layout for message kind ") + to_string(kind));
        return false;
    }
    if (!parse_fields(*l, fields, out, error)) {
        reset_keep_raw(out);
        return false;
    }
    return true;
}

bool parse_ascii_sample(std::string_view line, Sample& out, std::string* error) {
    reset_keep_raw(out);
    while (!line.empty() && (line.back() == '\r' || line.back() == '\n'))
        line.remove_suffix(1);
    const LineCheck c = check_line(line);
    if (c.status != LineStatus::Ok) {
        if (error) {
            *error = std::string(to_string(c.status)) + ": " + c.reason;
            if (c.status == LineStatus::BadChecksum) {
                *error += " (line says " +
                          format_hex(c.expected, c.mode == ChecksumMode::Crc16 ? 4 : 2) +
                          ", computed " +
                          format_hex(c.computed, c.mode == ChecksumMode::Crc16 ? 4 : 2) + ")";
            }
        }
        return false;
    }
    const Layout* l = find_layout(c.code);
    if (!l) {
        set_error(error, "VN" + std::string(c.code) + " is not an async data message");
        return false;
    }
    if (c.body.size() <= c.header.size()) {
        set_error(error, "VN" + std::string(c.code) + ": no data fields");
        return false;
    }
    if (!parse_fields(*l, c.body.substr(c.header.size() + 1), out, error)) {
        reset_keep_raw(out);
        return false;
    }
    out.raw.assign(line);
    return true;
}

bool ascii_sample_ok(std::string_view line, const LineCheck& check, Sample& scratch,
                     std::string* error) {
    if (check.status == LineStatus::Ok) {
        const Layout* l = find_layout(check.code);
        if (l && check.body.size() > check.header.size() &&
            fields_ok_fast(*l, check.body.substr(check.header.size() + 1), scratch))
            return true;
    }
    // Anything unusual: the parser itself gives the verdict and the message.
    return parse_ascii_sample(line, scratch, error);
}

}  // namespace imuwb::protocol
