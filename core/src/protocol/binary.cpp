#include "imuwb/protocol/binary.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "imuwb/protocol/checksum.hpp"

#include "si_units.hpp"

namespace imuwb::protocol {
namespace {

using namespace si;

// --- little-endian readers (memcpy: no aliasing or alignment UB) ---------------------------------
std::uint32_t rd_u32(const std::uint8_t* p) noexcept {
    return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
           (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
std::uint64_t rd_u64(const std::uint8_t* p) noexcept {
    return static_cast<std::uint64_t>(rd_u32(p)) |
           (static_cast<std::uint64_t>(rd_u32(p + 4)) << 32);
}
double rd_f32(const std::uint8_t* p) noexcept {
    const std::uint32_t bits = rd_u32(p);
    float f = 0.0f;
    std::memcpy(&f, &bits, sizeof f);
    return static_cast<double>(f);
}
Eigen::Vector3d rd_vec3(const std::uint8_t* p) noexcept {
    return {rd_f32(p), rd_f32(p + 4), rd_f32(p + 8)};
}

// --- little-endian writers ----------------------------------------------------------------------
void wr_u32(std::uint8_t* p, std::uint32_t v) noexcept {
    for (int i = 0; i < 4; ++i)
        p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void wr_u64(std::uint8_t* p, std::uint64_t v) noexcept {
    for (int i = 0; i < 8; ++i)
        p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
float to_f32(double v) noexcept {
    constexpr double kMax = std::numeric_limits<float>::max();
    if (std::isfinite(v) && std::fabs(v) > kMax)  // double -> float out of range is UB
        return v > 0 ? std::numeric_limits<float>::infinity()
                     : -std::numeric_limits<float>::infinity();
    return static_cast<float>(v);
}
void wr_f32(std::uint8_t* p, double v) noexcept {
    const float f = to_f32(v);
    std::uint32_t bits = 0;
    std::memcpy(&bits, &f, sizeof bits);
    wr_u32(p, bits);
}
void wr_vec3(std::uint8_t* p, const Eigen::Vector3d& v) noexcept {
    for (int i = 0; i < 3; ++i)
        wr_f32(p + 4 * i, v[i]);
}

// What one packet carried, before resolving the single Sample slots.
struct Decoded {
    std::uint32_t have = 0;  // field:: bits of values found (compensated)
    bool uncomp_mag = false, uncomp_accel = false, uncomp_gyro = false;
    Eigen::Vector3d u_mag = Eigen::Vector3d::Zero(), u_accel = Eigen::Vector3d::Zero(),
                    u_gyro = Eigen::Vector3d::Zero();
    bool lin_body = false, lin_ned = false;
    Eigen::Vector3d lin_b = Eigen::Vector3d::Zero(), lin_n = Eigen::Vector3d::Zero();
};

// What a (group, field) pair carries. Several groups carry the same content (Common and IMU
// both have Accel, Common and Time both TimeStartup, ...): decode and encode are written once
// per content, not once per group.
enum class Content {
    None,
    TimeStartup,    // u64 ns
    Ypr,            // 3 x f32 deg
    Quat,           // 4 x f32, x y z w
    Gyro,           // 3 x f32 rad/s (compensated)
    Accel,          // 3 x f32 m/s^2 (compensated)
    Mag,            // 3 x f32 Gauss (compensated)
    ImuUncomp,      // Common.Imu: uncompensated accel, then gyro
    MagPres,        // Common.MagPres: mag (Gauss), temperature (degC), pressure (kPa)
    DeltaThetaVel,  // Common.DeltaTheta: dt, delta theta (deg), delta velocity
    UncompMag,
    UncompAccel,
    UncompGyro,
    Temp,
    Pres,
    DeltaTheta,  // IMU.DeltaTheta: dt, delta theta (deg)
    DeltaVel,
    LinBody,
    LinNed,
};

Content content_of(int g, int bit) noexcept {
    const auto f = static_cast<std::uint16_t>(1u << bit);
    if (g == kGroupCommon) {
        switch (f) {
            case common_field::TimeStartup:
                return Content::TimeStartup;
            case common_field::YawPitchRoll:
                return Content::Ypr;
            case common_field::Quaternion:
                return Content::Quat;
            case common_field::AngularRate:
                return Content::Gyro;
            case common_field::Accel:
                return Content::Accel;
            case common_field::Imu:
                return Content::ImuUncomp;
            case common_field::MagPres:
                return Content::MagPres;
            case common_field::DeltaTheta:
                return Content::DeltaThetaVel;
            default:
                return Content::None;
        }
    }
    if (g == kGroupTime) return f == time_field::TimeStartup ? Content::TimeStartup : Content::None;
    if (g == kGroupImu) {
        switch (f) {
            case imu_field::UncompMag:
                return Content::UncompMag;
            case imu_field::UncompAccel:
                return Content::UncompAccel;
            case imu_field::UncompGyro:
                return Content::UncompGyro;
            case imu_field::Temp:
                return Content::Temp;
            case imu_field::Pres:
                return Content::Pres;
            case imu_field::DeltaTheta:
                return Content::DeltaTheta;
            case imu_field::DeltaVel:
                return Content::DeltaVel;
            case imu_field::Mag:
                return Content::Mag;
            case imu_field::Accel:
                return Content::Accel;
            case imu_field::AngularRate:
                return Content::Gyro;
            default:
                return Content::None;
        }
    }
    if (g == kGroupAttitude) {
        switch (f) {
            case attitude_field::YawPitchRoll:
                return Content::Ypr;
            case attitude_field::Quaternion:
                return Content::Quat;
            case attitude_field::LinearAccelBody:
                return Content::LinBody;
            case attitude_field::LinearAccelNed:
                return Content::LinNed;
            default:
                return Content::None;
        }
    }
    return Content::None;
}

void decode_field(int g, int bit, const std::uint8_t* p, Sample& s, Decoded& d) {
    switch (content_of(g, bit)) {
        case Content::None:
            break;
        case Content::TimeStartup:
            s.time_startup_ns = rd_u64(p);
            s.fields |= field::TimeStartup;
            break;
        case Content::Ypr:
            s.ypr_rad = rd_vec3(p) * kDegToRad;
            s.fields |= field::Ypr;
            break;
        case Content::Quat:
            s.quat = Eigen::Quaterniond(rd_f32(p + 12), rd_f32(p), rd_f32(p + 4), rd_f32(p + 8));
            s.fields |= field::Quaternion;
            break;
        case Content::Gyro:
            s.gyro = rd_vec3(p);
            d.have |= field::Gyro;
            break;
        case Content::Accel:
            s.accel = rd_vec3(p);
            d.have |= field::Accel;
            break;
        case Content::Mag:
            s.mag_T = rd_vec3(p) * kGaussToTesla;
            d.have |= field::Mag;
            break;
        case Content::ImuUncomp:
            d.u_accel = rd_vec3(p);
            d.u_gyro = rd_vec3(p + 12);
            d.uncomp_accel = d.uncomp_gyro = true;
            break;
        case Content::MagPres:
            s.mag_T = rd_vec3(p) * kGaussToTesla;
            s.temperature_C = rd_f32(p + 12);
            s.pressure_Pa = rd_f32(p + 16) * kKpaToPa;
            d.have |= field::Mag;
            s.fields |= field::Temperature | field::Pressure;
            break;
        case Content::DeltaThetaVel:
            s.dt = rd_f32(p);
            s.delta_theta = rd_vec3(p + 4) * kDegToRad;
            s.delta_vel = rd_vec3(p + 16);
            s.fields |= field::DeltaTheta | field::DeltaVelocity;
            break;
        case Content::UncompMag:
            d.u_mag = rd_vec3(p) * kGaussToTesla;
            d.uncomp_mag = true;
            break;
        case Content::UncompAccel:
            d.u_accel = rd_vec3(p);
            d.uncomp_accel = true;
            break;
        case Content::UncompGyro:
            d.u_gyro = rd_vec3(p);
            d.uncomp_gyro = true;
            break;
        case Content::Temp:
            s.temperature_C = rd_f32(p);
            s.fields |= field::Temperature;
            break;
        case Content::Pres:
            s.pressure_Pa = rd_f32(p) * kKpaToPa;
            s.fields |= field::Pressure;
            break;
        case Content::DeltaTheta:
            s.dt = rd_f32(p);
            s.delta_theta = rd_vec3(p + 4) * kDegToRad;
            s.fields |= field::DeltaTheta;
            break;
        case Content::DeltaVel:
            s.delta_vel = rd_vec3(p);
            s.fields |= field::DeltaVelocity;
            break;
        case Content::LinBody:
            d.lin_b = rd_vec3(p);
            d.lin_body = true;
            break;
        case Content::LinNed:
            d.lin_n = rd_vec3(p);
            d.lin_ned = true;
            break;
    }
}

void resolve(const Decoded& d, Sample& s) {
    if (d.have & (field::Mag | field::Accel | field::Gyro)) {
        s.fields |= d.have;
    } else if (d.uncomp_mag || d.uncomp_accel || d.uncomp_gyro) {
        if (d.uncomp_mag) {
            s.mag_T = d.u_mag;
            s.fields |= field::Mag;
        }
        if (d.uncomp_accel) {
            s.accel = d.u_accel;
            s.fields |= field::Accel;
        }
        if (d.uncomp_gyro) {
            s.gyro = d.u_gyro;
            s.fields |= field::Gyro;
        }
        s.fields |= field::Uncompensated;
    }
    if (d.lin_body) {
        s.lin_accel = d.lin_b;
        s.fields |= field::LinearAccelBody;
    } else if (d.lin_ned) {
        s.lin_accel = d.lin_n;
        s.fields |= field::LinearAccelNed;
    }
    if (s.has(field::Ypr) && !s.has(field::Quaternion)) {
        s.quat = quat_from_ypr(s.ypr_rad);
        s.fields |= field::Quaternion;
    } else if (s.has(field::Quaternion) && !s.has(field::Ypr)) {
        s.ypr_rad = ypr_from_quat(s.quat);
        s.fields |= field::Ypr;
    }
}

void encode_field(int g, int bit, std::uint8_t* p, const Sample& s) {
    switch (content_of(g, bit)) {
        case Content::None:
            break;
        case Content::TimeStartup:
            wr_u64(p, s.time_startup_ns);
            break;
        case Content::Ypr:
            wr_vec3(p, s.ypr_rad * kRadToDeg);
            break;
        case Content::Quat:
            wr_f32(p, s.quat.x());
            wr_f32(p + 4, s.quat.y());
            wr_f32(p + 8, s.quat.z());
            wr_f32(p + 12, s.quat.w());
            break;
        case Content::Gyro:
        case Content::UncompGyro:
            wr_vec3(p, s.gyro);
            break;
        case Content::Accel:
        case Content::UncompAccel:
            wr_vec3(p, s.accel);
            break;
        case Content::Mag:
        case Content::UncompMag:
            wr_vec3(p, s.mag_T / kGaussToTesla);
            break;
        case Content::ImuUncomp:
            wr_vec3(p, s.accel);
            wr_vec3(p + 12, s.gyro);
            break;
        case Content::MagPres:
            wr_vec3(p, s.mag_T / kGaussToTesla);
            wr_f32(p + 12, s.temperature_C);
            wr_f32(p + 16, s.pressure_Pa / kKpaToPa);
            break;
        case Content::DeltaThetaVel:
            wr_f32(p, s.dt);
            wr_vec3(p + 4, s.delta_theta * kRadToDeg);
            wr_vec3(p + 16, s.delta_vel);
            break;
        case Content::Temp:
            wr_f32(p, s.temperature_C);
            break;
        case Content::Pres:
            wr_f32(p, s.pressure_Pa / kKpaToPa);
            break;
        case Content::DeltaTheta:
            wr_f32(p, s.dt);
            wr_vec3(p + 4, s.delta_theta * kRadToDeg);
            break;
        case Content::DeltaVel:
            wr_vec3(p, s.delta_vel);
            break;
        case Content::LinBody:
        case Content::LinNed:
            wr_vec3(p, s.lin_accel);
            break;
    }
}

bool fail(std::string* error, std::string msg) {
    if (error) *error = std::move(msg);
    return false;
}

std::string hex4(unsigned v) {
    static constexpr char kHex[] = "0123456789ABCDEF";
    std::string s = "0x0000";
    for (int i = 0; i < 4; ++i)
        s[static_cast<std::size_t>(5 - i)] = kHex[(v >> (4 * i)) & 0xF];
    return s;
}

}  // namespace

BinarySelection& BinarySelection::add(int group_index, std::uint16_t fields) noexcept {
    if (group_index < 0 || group_index > 7) return *this;
    groups = static_cast<std::uint8_t>(groups | (1u << group_index));
    masks[static_cast<std::size_t>(group_index)] =
        static_cast<std::uint16_t>(masks[static_cast<std::size_t>(group_index)] | fields);
    return *this;
}

bool decode_binary_packet(std::span<const std::uint8_t> bytes, Sample& out, std::string* error,
                          std::size_t* consumed) {
    {
        std::string raw = std::move(out.raw);
        out = Sample{};
        out.raw = std::move(raw);
        out.raw.clear();
    }
    BinaryHeader h;
    const char* why = "";
    const HeaderParse hp = parse_binary_header(bytes, h, &why);
    if (hp == HeaderParse::NeedMore)
        return fail(error, "binary packet truncated inside its header (" +
                               std::to_string(bytes.size()) + " bytes)");
    if (hp == HeaderParse::Invalid) return fail(error, std::string("byte 0: ") + why);
    const std::size_t size = h.packet_size();
    if (bytes.size() < size)
        return fail(error, "binary packet truncated: the header at byte 0 describes " +
                               std::to_string(size) + " bytes, only " +
                               std::to_string(bytes.size()) + " present");
    const auto packet = bytes.first(size);
    if (!binary_crc_ok(packet)) {
        const std::uint16_t computed = crc16(packet.subspan(1, size - 3));
        const unsigned sent = (static_cast<unsigned>(packet[size - 2]) << 8) | packet[size - 1];
        return fail(error, "binary packet CRC mismatch at byte " + std::to_string(size - 2) +
                               ": packet says " + hex4(sent) + ", computed " + hex4(computed));
    }
    Decoded d;
    const std::uint8_t* p = packet.data() + h.header_size;
    for (int g = 0; g < kBinaryGroupCount; ++g) {
        if (!(h.groups & (1u << g))) continue;
        const std::uint16_t m = h.masks[static_cast<std::size_t>(g)];
        for (int b = 0; b < 16; ++b) {
            if (!(m & (1u << b))) continue;
            decode_field(g, b, p, out, d);
            p += binary_field_size(g, b);
        }
    }
    resolve(d, out);
    out.kind = MessageKind::Binary;
    if (consumed) *consumed = size;
    return true;
}

std::vector<std::uint8_t> encode_binary_packet(const BinarySelection& sel, const Sample& s,
                                               std::string* error) {
    std::vector<std::uint8_t> out;
    // Header first, then let parse_binary_header validate it and size the payload.
    out.push_back(kBinarySync);
    out.push_back(sel.groups);
    for (int g = 0; g < kBinaryGroupCount; ++g) {
        if (!(sel.groups & (1u << g))) continue;
        const std::uint16_t m = sel.masks[static_cast<std::size_t>(g)];
        out.push_back(static_cast<std::uint8_t>(m & 0xFF));
        out.push_back(static_cast<std::uint8_t>(m >> 8));
    }
    BinaryHeader h;
    const char* why = "";
    if (parse_binary_header(out, h, &why) != HeaderParse::Ok) {
        fail(error, std::string("cannot encode this selection: ") + why);
        return {};
    }
    out.resize(h.packet_size(), 0);
    std::uint8_t* p = out.data() + h.header_size;
    for (int g = 0; g < kBinaryGroupCount; ++g) {
        if (!(h.groups & (1u << g))) continue;
        const std::uint16_t m = h.masks[static_cast<std::size_t>(g)];
        for (int b = 0; b < 16; ++b) {
            if (!(m & (1u << b))) continue;
            encode_field(g, b, p, s);
            p += binary_field_size(g, b);
        }
    }
    const std::size_t n = out.size();
    const std::uint16_t crc = crc16(std::span<const std::uint8_t>(out).subspan(1, n - 3));
    out[n - 2] = static_cast<std::uint8_t>(crc >> 8);
    out[n - 1] = static_cast<std::uint8_t>(crc & 0xFF);
    return out;
}

}  // namespace imuwb::protocol
