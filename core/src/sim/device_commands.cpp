// VirtualVn100: receiving and executing host commands (vectornav-protocol.md sections 2-4).
#include <bit>
#include <cctype>
#include <cstdio>

#include "ascii_format.hpp"
#include "device_impl.hpp"
#include "imuwb/protocol/ascii.hpp"
#include "imuwb/protocol/checksum.hpp"
#include "imuwb/protocol/number.hpp"

namespace imuwb::sim {

using protocol::ChecksumMode;
using protocol::MessageKind;

namespace {

// $VNERR codes (vectornav-protocol.md section 3.1).
enum Err : int {
    kBufferOverflow = 0x02,
    kBadChecksum = 0x03,
    kInvalidCommand = 0x04,
    kNotEnoughParams = 0x05,
    kTooManyParams = 0x06,
    kInvalidParam = 0x07,
    kInvalidRegister = 0x08,
    kUnauthorized = 0x09,
    kInsufficientBaud = 0x0C,
};

std::vector<std::string_view> split(std::string_view s) {
    std::vector<std::string_view> v;
    std::size_t pos = 0;
    while (true) {
        const auto c = s.find(',', pos);
        v.push_back(s.substr(pos, c == std::string_view::npos ? std::string_view::npos : c - pos));
        if (c == std::string_view::npos) break;
        pos = c + 1;
    }
    return v;
}

bool is_hex(std::string_view s) {
    for (char c : s)
        if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
    return !s.empty();
}

// The async message whose values a measurement register holds (27 -> YMR), or Unknown.
MessageKind measurement_register(int id) {
    for (auto k : {MessageKind::YPR, MessageKind::QTN, MessageKind::QMR, MessageKind::MAG,
                   MessageKind::ACC, MessageKind::GYR, MessageKind::MAR, MessageKind::YMR,
                   MessageKind::YBA, MessageKind::YIA, MessageKind::IMU, MessageKind::DTV})
        if (protocol::register_of(k) == id) return k;
    return MessageKind::Unknown;
}

bool parse_register_id(std::string_view t, int& id) {
    std::uint64_t v = 0;
    if (protocol::parse_uint(t, v) != protocol::NumberStatus::Ok || v > 255) return false;
    id = static_cast<int>(v);
    return true;
}

}  // namespace

void VirtualVn100::Impl::receive(std::string_view bytes) {
    if (!connected_at(now)) return;  // nobody is listening
    for (char c : bytes) {
        if (c == '\r' || c == '\n') {
            if (rx_overflow) {
                rx_overflow = false;
            } else if (!rx.empty()) {
                const std::string line = std::move(rx);
                rx.clear();
                if (boot_until < 0) handle_line(line);  // lost while the device boots
            }
            rx.clear();
            continue;
        }
        if (c == '$') {
            rx.assign(1, '$');  // a '$' always starts a new command
            rx_overflow = false;
            continue;
        }
        if (rx.empty() || rx_overflow) continue;  // bytes outside a command are ignored
        rx.push_back(c);
        if (rx.size() > kInputBuffer) {
            rx.clear();
            rx_overflow = true;
            if (boot_until < 0) send_error(kBufferOverflow);
        }
    }
}

void VirtualVn100::Impl::handle_line(std::string_view line) {
    if (busy_until >= 0) {  // writing flash: answered afterwards
        if (deferred.size() < 16) deferred.emplace_back(line);
        return;
    }
    log.emplace_back(line);
    std::string_view body = line.substr(1);
    const auto star = body.rfind('*');
    if (star != std::string_view::npos) {
        const std::string_view digits = body.substr(star + 1);
        body = body.substr(0, star);
        if (digits != "XX" && digits != "XXXX") {
            std::uint64_t given = 0;
            const bool ok =
                (digits.size() == 2 || digits.size() == 4) && is_hex(digits) &&
                protocol::parse_uint(digits, given, 16) == protocol::NumberStatus::Ok &&
                given == (digits.size() == 2 ? protocol::xor8(body) : protocol::crc16(body));
            if (!ok) return send_error(kBadChecksum);
        }
    }
    for (char c : body)
        if (c < 0x20 || c > 0x7E) return send_error(kInvalidCommand);
    execute(body);
}

void VirtualVn100::Impl::execute(std::string_view body) {
    const auto tok = split(body);
    if (tok[0].size() != 5 || tok[0].substr(0, 2) != "VN") return send_error(kInvalidCommand);
    const std::string_view code = tok[0].substr(2);
    auto one_flag = [&]() -> bool {  // ",0" or ",1"
        if (tok.size() < 2) return send_error(kNotEnoughParams), false;
        if (tok.size() > 2) return send_error(kTooManyParams), false;
        if (tok[1] != "0" && tok[1] != "1") return send_error(kInvalidParam), false;
        return true;
    };
    if (code == "RRG") return read_register(tok);
    if (code == "WRG") return write_register(body, tok);
    if (code == "ASY") {
        if (!one_flag()) return;
        paused = tok[1] == "0";
        send_reply(body);
        return;
    }
    if (code == "KMD" || code == "KAD") {
        if (!one_flag()) return;
        (code == "KMD" ? kmd : kad) = tok[1] == "1";
        send_reply(body);
        return;
    }
    if (code == "WNV" || code == "RST" || code == "RFS") {
        if (tok.size() > 1) return send_error(kTooManyParams);
        if (code == "WNV") {
            saved = cur;
            busy_until = now + kFlashNs;  // the echo comes when the flash is written
            return;
        }
        pending_reset_at = send_reply(body);
        pending_reset = code == "RFS";
        return;
    }
    if (code == "BOM") {
        if (tok.size() < 2) return send_error(kNotEnoughParams);
        if (tok.size() > 2) return send_error(kTooManyParams);
        if (tok[1] != "1" && tok[1] != "2" && tok[1] != "3") return send_error(kInvalidParam);
        const auto& cfg = cur.binary[static_cast<std::size_t>(tok[1][0] - '1')];
        if (cfg.groups == 0) return send_error(kInvalidParam);
        const auto packet = protocol::encode_binary_packet(selection_of(cfg), poll_sample());
        if (packet.empty()) return send_error(kInvalidParam);
        ++counters.binary_packets;
        queue(std::string(reinterpret_cast<const char*>(packet.data()), packet.size()));
        return;
    }
    // $VNTAR (absent on the firmware generations checked, ERR 04 per FW3DOC), $VNSGB, $VNFWU
    // (not simulated) and every unknown code.
    send_error(kInvalidCommand);
}

protocol::Sample VirtualVn100::Impl::poll_sample() {
    const double dt = last_poll > 0 ? static_cast<double>(now - last_poll) * 1e-9 : 1.0 / 40.0;
    last_poll = now;
    protocol::Sample s = poll_bank->sample(now, dt > 0 ? dt : 1.0 / 800.0);
    compensate(s);
    return s;
}

std::size_t compensation_slot(int reg) noexcept {
    return reg == protocol::reg::MagCompensation     ? kMagComp
           : reg == protocol::reg::AccelCompensation ? kAccelComp
                                                     : kGyroComp;
}

void VirtualVn100::Impl::compensate(protocol::Sample& s) const {
    const auto apply = [](const protocol::Compensation& c, Eigen::Vector3d v) {
        if (c.is_identity()) return v;
        Eigen::Vector3d d = v - Eigen::Vector3d(c.b[0], c.b[1], c.b[2]);
        Eigen::Vector3d r3;
        for (int r = 0; r < 3; ++r)
            r3[r] = c.c[static_cast<std::size_t>(3 * r)] * d[0] +
                    c.c[static_cast<std::size_t>(3 * r + 1)] * d[1] +
                    c.c[static_cast<std::size_t>(3 * r + 2)] * d[2];
        return r3;
    };
    constexpr double kGaussPerTesla = 1e4;
    s.mag_T = apply(cur.comp[kMagComp], s.mag_T * kGaussPerTesla) / kGaussPerTesla;
    const Eigen::Vector3d accel = apply(cur.comp[kAccelComp], s.accel);
    s.lin_accel += accel - s.accel;
    s.accel = accel;
    s.gyro = apply(cur.comp[kGyroComp], s.gyro);
    s.delta_theta = s.gyro * s.dt;
    s.delta_vel = s.accel * s.dt;
}

void VirtualVn100::Impl::read_register(const std::vector<std::string_view>& tok) {
    if (tok.size() < 2) return send_error(kNotEnoughParams);
    int id = -1;
    if (!parse_register_id(tok[1], id)) return send_error(kInvalidRegister);
    int port = 0;
    if (tok.size() > 3 || (tok.size() == 3 && id != 5 && id != 6 && id != 7))
        return send_error(kTooManyParams);
    if (tok.size() == 3) {
        if (tok[2] != "1" && tok[2] != "2") return send_error(kInvalidParam);
        port = tok[2][0] - '0';
    }
    std::optional<std::string> values;
    switch (id) {
        case protocol::reg::UserTag:
            values = cur.user_tag;
            break;
        case protocol::reg::Model:
            values = "VN-100T";
            break;
        case protocol::reg::HardwareRevision:
            values = "4";
            break;
        case protocol::reg::SerialNumber:
            values = serial;
            break;
        case protocol::reg::FirmwareVersion:
            values = "2.1.0.0";
            break;
        case protocol::reg::BaudRate:
            values = protocol::format_baud({cur.baud, port});
            break;
        case protocol::reg::AsyncDataOutputType:
            values = protocol::format_ador({cur.ador, port});
            break;
        case protocol::reg::AsyncDataOutputFrequency:
            values = protocol::format_adof({cur.adof, port});
            break;
        case protocol::reg::CommunicationProtocolControl:
            values = protocol::format_comm_protocol_control(cur.comm);
            break;
        case protocol::reg::BinaryOutput1:
        case protocol::reg::BinaryOutput2:
        case protocol::reg::BinaryOutput3:
            values = protocol::format_binary_output(
                cur.binary[static_cast<std::size_t>(id - protocol::reg::BinaryOutput1)]);
            break;
        case protocol::reg::MagCompensation:
        case protocol::reg::AccelCompensation:
        case protocol::reg::GyroCompensation: {
            // As the firmware prints its floats: signed, fixed decimals.
            const auto& c = cur.comp[compensation_slot(id)];
            std::string v;
            char buf[32];
            for (std::size_t i = 0; i < 12; ++i) {
                std::snprintf(buf, sizeof buf, "%s%+.6f", i ? "," : "",
                              i < 9 ? c.c[i] : c.b[i - 9]);
                v += buf;
            }
            values = v;
            break;
        }
        default: {
            const auto kind = measurement_register(id);
            if (kind == MessageKind::Unknown) return send_error(kInvalidRegister);
            values = detail::data_fields(kind, poll_sample());
        }
    }
    if (!values) return send_error(kInvalidParam);
    std::string body = "VNRRG,";
    body += tok[1];
    if (!values->empty()) body += "," + *values;
    send_reply(body);
}

void VirtualVn100::Impl::write_register(std::string_view body,
                                        const std::vector<std::string_view>& tok) {
    if (tok.size() < 3) {
        if (tok.size() == 2) {
            int id = -1;
            if (!parse_register_id(tok[1], id)) return send_error(kInvalidRegister);
        }
        return send_error(kNotEnoughParams);
    }
    int id = -1;
    if (!parse_register_id(tok[1], id)) return send_error(kInvalidRegister);
    const std::size_t n = tok.size() - 2;
    const std::string_view values = body.substr(tok[0].size() + tok[1].size() + 2);
    DeviceSettings next = cur;
    std::optional<std::uint32_t> new_baud;
    switch (id) {
        case protocol::reg::UserTag:
            if (n > 1) return send_error(kTooManyParams);
            if (!protocol::format_user_tag(values)) return send_error(kInvalidParam);
            next.user_tag = std::string(values);
            break;
        case protocol::reg::BaudRate: {
            if (n > 2) return send_error(kTooManyParams);
            protocol::BaudSetting b;
            if (!protocol::parse_baud(values, b) || !protocol::is_valid_baud(b.baud))
                return send_error(kInvalidParam);
            if (b.port == 2) break;  // the other serial port: not simulated, accepted
            next.baud = b.baud;
            new_baud = b.baud;
            break;
        }
        case protocol::reg::AsyncDataOutputType: {
            if (n > 2) return send_error(kTooManyParams);
            protocol::AdorSetting a;
            if (!protocol::parse_ador(values, a)) return send_error(kInvalidParam);
            const auto* info = protocol::ador_info(a.code);
            if (!info || !info->vn100 || (a.code != 0 && info->kind == MessageKind::Unknown))
                return send_error(kInvalidParam);
            if (a.port != 2) next.ador = a.code;
            break;
        }
        case protocol::reg::AsyncDataOutputFrequency: {
            if (n > 2) return send_error(kTooManyParams);
            protocol::AdofSetting a;
            if (!protocol::parse_adof(values, a) || !protocol::is_valid_async_rate(a.hz))
                return send_error(kInvalidParam);
            if (a.port != 2) next.adof = a.hz;
            break;
        }
        case protocol::reg::CommunicationProtocolControl: {
            if (n < 7) return send_error(kNotEnoughParams);
            if (n > 7) return send_error(kTooManyParams);
            protocol::CommProtocolControl c;
            if (!protocol::parse_comm_protocol_control(values, c) || c.serial_checksum > 3 ||
                c.error_mode > 2)
                return send_error(kInvalidParam);
            next.comm = c;
            break;
        }
        case protocol::reg::BinaryOutput1:
        case protocol::reg::BinaryOutput2:
        case protocol::reg::BinaryOutput3: {
            if (n < 3) return send_error(kNotEnoughParams);
            std::uint64_t groups = 0;
            if (protocol::parse_uint(tok[4], groups, 16) != protocol::NumberStatus::Ok ||
                groups > 0xFF)
                return send_error(kInvalidParam);
            const std::size_t expected = 3 + static_cast<std::size_t>(std::popcount(groups));
            if (n < expected) return send_error(kNotEnoughParams);
            if (n > expected) return send_error(kTooManyParams);
            protocol::BinaryOutputConfig c;
            if (!protocol::parse_binary_output(values, c) || c.async_mode > 3)
                return send_error(kInvalidParam);
            if (c.groups != 0) {
                protocol::Sample probe;
                if (protocol::encode_binary_packet(selection_of(c), probe).empty())
                    return send_error(kInvalidParam);
            }
            next.binary[static_cast<std::size_t>(id - protocol::reg::BinaryOutput1)] = c;
            break;
        }
        case protocol::reg::MagCompensation:
        case protocol::reg::AccelCompensation:
        case protocol::reg::GyroCompensation: {
            if (n < 12) return send_error(kNotEnoughParams);
            if (n > 12) return send_error(kTooManyParams);
            protocol::Compensation c;
            if (!protocol::parse_compensation(values, c)) return send_error(kInvalidParam);
            for (auto& v : c.c)
                v = static_cast<double>(static_cast<float>(v));
            for (auto& v : c.b)
                v = static_cast<double>(static_cast<float>(v));
            next.comp[compensation_slot(id)] = c;
            break;
        }
        default:
            if (id >= 1 && id <= 4) return send_error(kUnauthorized);
            if (measurement_register(id) != MessageKind::Unknown) return send_error(kUnauthorized);
            return send_error(kInvalidRegister);
    }
    if (!fits_baud(next)) return send_error(kInsufficientBaud);
    const bool reschedule = next.adof != cur.adof || next.binary != cur.binary;
    // The reply goes out in the current checksum mode and at the current baud.
    std::string reply = "VNWRG,";
    reply += tok[1];
    reply += ",";
    reply += values;
    const std::int64_t sent = send_reply(reply);
    next.baud = cur.baud;  // switched after the reply has left
    cur = next;
    if (new_baud && *new_baud != cur.baud) {
        pending_baud = *new_baud;
        pending_baud_at = sent;
    }
    if (reschedule) realign_schedules();
}

std::size_t VirtualVn100::Impl::async_line_bytes(std::uint32_t ador,
                                                 const protocol::CommProtocolControl& comm) const {
    const auto* info = protocol::ador_info(ador);
    if (!info || ador == 0 || info->kind == MessageKind::Unknown) return 0;
    const detail::Truth t = detail::truth_of(model);
    protocol::Sample s;
    s.ypr_rad = t.ypr_rad;
    s.quat = t.q_nb;
    s.accel = t.specific_force;
    s.mag_T = t.mag_T;
    s.temperature_C = model.temperature_C;
    s.pressure_Pa = 101325.0;
    s.dt = 0.025;
    std::string body = std::string(info->header) + "," + detail::data_fields(info->kind, s);
    if (comm.serial_status) body += ",S0000";
    if (comm.serial_count) body += ",T1000000";
    return protocol::frame_ascii(body, mode_of(comm)).size() + 2;
}

bool VirtualVn100::Impl::fits_baud(const DeviceSettings& s) const {
    double bytes_per_s = 0;
    if (s.ador != 0 && s.adof > 0)
        bytes_per_s += s.adof * static_cast<double>(async_line_bytes(s.ador, s.comm));
    for (const auto& b : s.binary) {
        if (b.rate_divisor == 0 || (b.async_mode & 1) == 0 || b.groups == 0) continue;
        protocol::Sample probe;
        const auto packet = protocol::encode_binary_packet(selection_of(b), probe);
        bytes_per_s += b.rate_hz(kImuRateHz) * static_cast<double>(packet.size());
    }
    return bytes_per_s <= static_cast<double>(s.baud) / 10.0;
}

}  // namespace imuwb::sim
