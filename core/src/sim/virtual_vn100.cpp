// VirtualVn100: construction, simulated time, output queue, baud budget and faults.
#include "imuwb/sim/virtual_vn100.hpp"

#include <stdexcept>

#include "ascii_format.hpp"
#include "device_impl.hpp"
#include "imuwb/protocol/ascii.hpp"
#include "imuwb/protocol/number.hpp"

namespace imuwb::sim {

using protocol::ChecksumMode;

namespace {

std::uint32_t ador_of_type(const std::string& type) {
    std::string up;
    for (char c : type)
        up.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
    if (up == "OFF" || up == "0") return 0;
    if (up.size() == 5 && up.rfind("VN", 0) == 0) up = up.substr(2);
    const auto kind = protocol::kind_from_code(up);
    const auto code = protocol::ador_of(kind);
    const auto* info = code ? protocol::ador_info(*code) : nullptr;
    if (!info || !info->vn100)
        throw std::invalid_argument("unknown async output type '" + type +
                                    "' (expected YPR, QTN, QMR, MAG, ACC, GYR, MAR, YMR, YBA, YIA, "
                                    "IMU, DTV or OFF)");
    return *code;
}

std::int64_t binary_period(const protocol::BinaryOutputConfig& c) {
    return static_cast<std::int64_t>(c.rate_divisor) * 1'250'000;  // 800 Hz IMU clock
}

bool binary_active(const protocol::BinaryOutputConfig& c) {
    return c.rate_divisor > 0 && (c.async_mode & 1) != 0 && c.groups != 0;
}

std::int64_t seconds_ns(double s) {
    return static_cast<std::int64_t>(s * 1e9 + 0.5);
}

}  // namespace

protocol::BinarySelection selection_of(const protocol::BinaryOutputConfig& c) {
    protocol::BinarySelection sel;
    sel.groups = c.groups;
    sel.masks = c.masks;
    return sel;
}

VirtualVn100::Impl::Impl(SimOptions o)
    : opts(std::move(o)), fault_rng(detail::mix_seed(opts.seed, 4000)) {
    model = opts.model ? *opts.model : noise_model_for_profile(opts.profile);
    if (!protocol::is_valid_baud(opts.baud))
        throw std::invalid_argument("baud " + std::to_string(opts.baud) +
                                    " is not a VN-100 rate (9600, 19200, 38400, 57600, 115200, "
                                    "128000, 230400, 460800, 921600)");
    const double r = opts.rate_hz;
    if (!(r >= 0) || r != static_cast<double>(static_cast<std::uint32_t>(r)) ||
        !protocol::is_valid_async_rate(static_cast<std::uint32_t>(r)))
        throw std::invalid_argument("rate " + std::to_string(r) +
                                    " Hz is not a VN-100 async rate (1, 2, 4, 5, 10, 20, 25, 40, "
                                    "50, 100, 200)");
    cur.ador = ador_of_type(opts.async_type);
    cur.adof = static_cast<std::uint32_t>(r);
    cur.baud = opts.baud;
    for (std::size_t i = 0; i < 3; ++i) {
        const std::string& v = opts.binary_outputs[i];
        if (v.empty()) continue;
        protocol::BinaryOutputConfig c;
        std::string why;
        if (!protocol::parse_binary_output(v, c, &why) || c.async_mode > 3 ||
            (c.groups != 0 &&
             protocol::encode_binary_packet(selection_of(c), protocol::Sample{}).empty()))
            throw std::invalid_argument("binary output " + std::to_string(i + 1) + " '" + v +
                                        "': not a register " + std::to_string(75 + i) +
                                        " value (AsyncMode,RateDivisor,Groups,Fields...)" +
                                        (why.empty() ? "" : ": " + why));
        cur.binary[i] = c;
    }
    if (!fits_baud(cur))
        throw std::invalid_argument(
            opts.async_type + " at " + std::to_string(cur.adof) + " Hz (" +
            std::to_string(async_line_bytes(cur.ador, cur.comm)) + "-byte lines)" +
            (cur.binary[0].groups || cur.binary[1].groups || cur.binary[2].groups
                 ? std::string(" plus the binary outputs")
                 : std::string()) +
            " does not fit " + std::to_string(opts.baud) +
            " baud (10 bits per byte); choose a higher baud");
    saved = cur;  // the power-up state is what the flash holds
    serial = protocol::format_hex(detail::mix_seed(opts.seed, 77), 16) +
             protocol::format_hex(detail::mix_seed(opts.seed, 78) & 0xFFFFFFFFu, 8);
    async_bank = std::make_unique<detail::SensorBank>(model, cur.adof ? cur.adof : 40.0,
                                                      detail::mix_seed(opts.seed, 1000));
    poll_bank =
        std::make_unique<detail::SensorBank>(model, 40.0, detail::mix_seed(opts.seed, 2000));
    realign_schedules();
}

std::uint32_t slowest_fitting_baud(SimOptions o, std::uint32_t from) {
    for (const std::uint32_t b : protocol::kBaudRates) {
        if (b < from) continue;
        o.baud = b;
        try {
            const VirtualVn100 probe(o);
            return b;
        } catch (const std::invalid_argument&) {
            // does not fit (or another bad option, which the caller's own construction names)
        }
    }
    return 0;
}

ChecksumMode VirtualVn100::Impl::checksum_mode() const noexcept {
    return mode_of(cur.comm);
}

ChecksumMode VirtualVn100::Impl::mode_of(const protocol::CommProtocolControl& c) const noexcept {
    if (c.serial_checksum == 0) return ChecksumMode::None;
    return c.serial_checksum == opts.crc16_serial_checksum ? ChecksumMode::Crc16
                                                           : ChecksumMode::Xor8;
}

bool VirtualVn100::Impl::connected_at(std::int64_t t) const noexcept {
    const auto& f = opts.faults;
    if (f.disconnect_after_s < 0) return true;
    const std::int64_t d0 = seconds_ns(f.disconnect_after_s);
    if (t < d0) return true;
    if (f.reconnect_after_s < 0) return false;
    return t >= d0 + seconds_ns(f.reconnect_after_s);
}

bool VirtualVn100::Impl::stalled_at(std::int64_t t) const noexcept {
    const auto& f = opts.faults;
    if (f.stall_after_s < 0) return false;
    const std::int64_t s0 = seconds_ns(f.stall_after_s);
    return t >= s0 && t < s0 + seconds_ns(f.stall_for_s);
}

std::int64_t VirtualVn100::Impl::queue(std::string bytes) {
    const std::int64_t start = std::max(now, tx_free);
    const auto dur = static_cast<std::int64_t>(static_cast<double>(bytes.size()) * 10.0 * 1e9 /
                                               static_cast<double>(cur.baud));
    tx_free = start + dur;
    if (connected_at(now)) out.push_back({tx_free, cur.baud, std::move(bytes)});
    return tx_free;
}

std::int64_t VirtualVn100::Impl::send_reply(std::string_view body) {
    ++counters.replies;
    return queue(protocol::frame_ascii(body, checksum_mode()) + "\r\n");
}

void VirtualVn100::Impl::send_error(int code) {
    if (cur.comm.error_mode == 0) return;
    ++counters.errors;
    send_reply("VNERR," + protocol::format_hex(static_cast<std::uint64_t>(code), 2));
    if (cur.comm.error_mode == 2) cur.ador = 0;
}

bool VirtualVn100::Impl::send_async(std::string bytes) {
    const std::int64_t backlog = std::max<std::int64_t>(0, tx_free - now);
    const double backlog_bytes = static_cast<double>(backlog) * 1e-9 * cur.baud / 10.0;
    if (backlog_bytes + static_cast<double>(bytes.size()) > static_cast<double>(kOutputBuffer))
        return false;
    queue(std::move(bytes));
    return true;
}

void VirtualVn100::Impl::realign_schedules() {
    if (cur.adof > 0) {
        const std::int64_t p = kSecond / cur.adof;
        next_async = (now / p + 1) * p;
    }
    for (std::size_t i = 0; i < 3; ++i) {
        const std::int64_t p = binary_period(cur.binary[i]);
        if (p > 0) next_binary[i] = (now / p + 1) * p;
    }
}

void VirtualVn100::Impl::do_reset(bool factory_settings) {
    if (factory_settings) saved = factory;
    cur = saved;
    paused = false;
    kmd = kad = false;
    rx.clear();
    rx_overflow = false;
    deferred.clear();
    busy_until = -1;
    boot_until = now + kBootNs;
    ++counters.resets;
    realign_schedules();
}

namespace {

// A wrong checksum: the last digit replaced by another hex digit.
void corrupt_line(std::string& line, Rng& rng) {
    if (line.empty()) return;
    static constexpr char kHex[] = "0123456789ABCDEF";
    char& c = line.back();
    const auto old = std::string_view(kHex).find(c);
    const std::size_t shift = 1 + static_cast<std::size_t>(rng.next_u64() % 15);
    c = kHex[((old == std::string_view::npos ? 0 : old) + shift) % 16];
}

std::string garbage(Rng& rng) {
    const std::size_t n = 1 + static_cast<std::size_t>(rng.next_u64() % 24);
    std::string g(n, '\0');
    for (auto& b : g) {
        auto v = static_cast<unsigned char>(rng.next_u64() & 0xFF);
        // Never a frame start or a line ending: garbage between frames stays garbage.
        if (v == '$' || v == '\r' || v == '\n' || v == 0xFA) v = '#';
        b = static_cast<char>(v);
    }
    return g;
}

}  // namespace

void VirtualVn100::Impl::tick_async() {
    const auto* info = protocol::ador_info(cur.ador);
    if (cur.ador == 0 || !info || paused || boot_until >= 0 || !connected_at(now)) return;
    if (silenced || stalled_at(now)) {
        ++counters.stalled_samples;
        return;
    }
    const double dt = last_async > 0 ? static_cast<double>(now - last_async) * 1e-9
                                     : 1.0 / static_cast<double>(cur.adof);
    last_async = now;
    protocol::Sample s = async_bank->sample(now, dt);
    compensate(s);
    std::string body = "VN";
    body += info->header + 2;
    body.push_back(',');
    body += detail::data_fields(info->kind, s);
    ++output_count;
    if (cur.comm.serial_status) body += ",S0000";
    if (cur.comm.serial_count) body += ",T" + std::to_string(output_count);
    std::string line = protocol::frame_ascii(body, checksum_mode());

    const auto faults = draw_frame_faults(checksum_mode() != ChecksumMode::None);
    if (!faults) return;
    if (faults->corrupt) corrupt_line(line, fault_rng);
    if (!send_frame(line + "\r\n", *faults, counters.async_lines)) return;
    if (observer) observer(line);
}

void VirtualVn100::Impl::tick_binary(std::size_t i) {
    const auto& cfg = cur.binary[i];
    if (!binary_active(cfg) || paused || boot_until >= 0 || !connected_at(now)) return;
    if (silenced || stalled_at(now)) {
        ++counters.stalled_samples;
        return;
    }
    if (!binary_bank[i])
        binary_bank[i] = std::make_unique<detail::SensorBank>(
            model, kImuRateHz / cfg.rate_divisor, detail::mix_seed(opts.seed, 3000 + i));
    const double dt = last_binary[i] > 0 ? static_cast<double>(now - last_binary[i]) * 1e-9
                                         : static_cast<double>(binary_period(cfg)) * 1e-9;
    last_binary[i] = now;
    protocol::Sample s = binary_bank[i]->sample(now, dt);
    compensate(s);
    auto packet = protocol::encode_binary_packet(selection_of(cfg), s);
    if (packet.empty()) return;
    const auto faults = draw_frame_faults(true);
    if (!faults) return;
    if (faults->corrupt) packet[packet.size() - 1] ^= 0x01;  // the CRC no longer matches
    send_frame(std::string_view(reinterpret_cast<const char*>(packet.data()), packet.size()),
               *faults, counters.binary_packets);
}

std::optional<VirtualVn100::Impl::FrameFaults> VirtualVn100::Impl::draw_frame_faults(
    bool can_corrupt) {
    const auto& f = opts.faults;
    const double u_drop = fault_rng.uniform(), u_corrupt = fault_rng.uniform(),
                 u_garbage = fault_rng.uniform();
    if (u_drop < f.drop_prob) {
        ++counters.dropped;
        return std::nullopt;
    }
    return FrameFaults{can_corrupt && u_corrupt < f.corrupt_checksum_prob,
                       u_garbage < f.garbage_prob};
}

bool VirtualVn100::Impl::send_frame(std::string_view frame, const FrameFaults& faults,
                                    std::uint64_t& sent) {
    std::string bytes;
    if (faults.garbage) bytes = garbage(fault_rng);
    const std::size_t junk_bytes = bytes.size();
    bytes += frame;
    if (!send_async(std::move(bytes))) {
        ++counters.over_budget;
        return false;
    }
    ++sent;
    if (faults.corrupt) ++counters.corrupted;
    if (faults.garbage) {
        ++counters.garbage_bursts;
        counters.garbage_bytes += junk_bytes;
    }
    return true;
}

void VirtualVn100::Impl::process_until(std::int64_t target) {
    const auto& f = opts.faults;
    while (true) {
        std::int64_t t = target + 1;
        auto consider = [&t](std::int64_t c) { t = std::min(t, c); };
        if (pending_baud) consider(pending_baud_at);
        if (pending_reset) consider(pending_reset_at);
        if (boot_until >= 0) consider(boot_until);
        if (busy_until >= 0) consider(busy_until);
        if (cur.adof > 0) consider(next_async);
        for (std::size_t i = 0; i < 3; ++i)
            if (binary_period(cur.binary[i]) > 0) consider(next_binary[i]);
        if (f.disconnect_after_s >= 0) {
            const std::int64_t d0 = seconds_ns(f.disconnect_after_s);
            if (now < d0)
                consider(d0);
            else if (f.reconnect_after_s >= 0 && now < d0 + seconds_ns(f.reconnect_after_s))
                consider(d0 + seconds_ns(f.reconnect_after_s));
        }
        if (t > target) break;
        now = std::max(now, t);

        const bool c = connected_at(now);
        if (was_connected && !c) {
            ++counters.disconnects;
            // Bytes still on the wire are lost; what already left the device was received.
            std::erase_if(out, [this](const OutChunk& ch) { return ch.t_ns > now; });
            tx_free = now;
            rx.clear();
            deferred.clear();
        }
        was_connected = c;
        if (pending_baud && now >= pending_baud_at) {
            cur.baud = *pending_baud;
            pending_baud.reset();
        }
        if (pending_reset && now >= pending_reset_at) {
            const bool factory_settings = *pending_reset;
            pending_reset.reset();
            pending_baud.reset();
            do_reset(factory_settings);
        }
        if (boot_until >= 0 && now >= boot_until) boot_until = -1;
        if (busy_until >= 0 && now >= busy_until) {
            busy_until = -1;
            send_reply("VNWNV");
            while (!deferred.empty() && busy_until < 0 && !pending_reset) {
                const std::string line = std::move(deferred.front());
                deferred.pop_front();
                handle_line(line);
            }
        }
        if (cur.adof > 0 && now >= next_async) {
            tick_async();
            next_async += kSecond / cur.adof;
        }
        for (std::size_t i = 0; i < 3; ++i) {
            const std::int64_t p = binary_period(cur.binary[i]);
            if (p > 0 && now >= next_binary[i]) {
                tick_binary(i);
                next_binary[i] += p;
            }
        }
    }
    now = std::max(now, target);
}

// --- the public class -----------------------------------------------------------------------

VirtualVn100::VirtualVn100(SimOptions opts) : impl_(std::make_unique<Impl>(std::move(opts))) {}
VirtualVn100::~VirtualVn100() = default;
VirtualVn100::VirtualVn100(VirtualVn100&&) noexcept = default;
VirtualVn100& VirtualVn100::operator=(VirtualVn100&&) noexcept = default;

void VirtualVn100::write(std::string_view host_bytes) {
    impl_->receive(host_bytes);
}

void VirtualVn100::advance(std::chrono::nanoseconds dt) {
    if (dt.count() > 0) impl_->process_until(impl_->now + dt.count());
}

std::string VirtualVn100::read() {
    std::string s;
    for (auto& c : impl_->out)
        s += c.bytes;
    impl_->out.clear();
    return s;
}

std::vector<OutputChunk> VirtualVn100::read_chunks() {
    std::vector<OutputChunk> v;
    v.reserve(impl_->out.size());
    for (auto& c : impl_->out)
        v.push_back({std::chrono::nanoseconds(c.t_ns), c.baud, std::move(c.bytes)});
    impl_->out.clear();
    return v;
}

bool VirtualVn100::has_output() const noexcept {
    return !impl_->out.empty();
}
std::uint32_t VirtualVn100::baud() const noexcept {
    return impl_->cur.baud;
}
double VirtualVn100::async_rate_hz() const noexcept {
    return impl_->cur.adof;
}
std::uint32_t VirtualVn100::async_ador() const noexcept {
    return impl_->cur.ador;
}
std::string VirtualVn100::async_type() const {
    const auto* info = protocol::ador_info(impl_->cur.ador);
    if (!info || impl_->cur.ador == 0) return "OFF";
    return info->header + 2;
}
bool VirtualVn100::async_paused() const noexcept {
    return impl_->paused;
}
protocol::ChecksumMode VirtualVn100::output_checksum() const noexcept {
    return impl_->checksum_mode();
}
protocol::Compensation VirtualVn100::compensation(int reg) const noexcept {
    if (!protocol::is_compensation_register(reg)) return {};
    return impl_->cur.comp[compensation_slot(reg)];
}

protocol::CommProtocolControl VirtualVn100::protocol_control() const noexcept {
    return impl_->cur.comm;
}
protocol::BinaryOutputConfig VirtualVn100::binary_output(int n) const {
    if (n < 1 || n > 3) throw std::out_of_range("binary output must be 1, 2 or 3");
    return impl_->cur.binary[static_cast<std::size_t>(n - 1)];
}
std::chrono::nanoseconds VirtualVn100::now() const noexcept {
    return std::chrono::nanoseconds(impl_->now);
}
bool VirtualVn100::connected() const noexcept {
    return impl_->connected_at(impl_->now);
}
void VirtualVn100::set_silenced(bool on) noexcept {
    impl_->silenced = on;
}
void VirtualVn100::set_line_observer(std::function<void(std::string_view)> fn) {
    impl_->observer = std::move(fn);
}
const std::vector<std::string>& VirtualVn100::command_log() const noexcept {
    return impl_->log;
}
const SimCounters& VirtualVn100::counters() const noexcept {
    return impl_->counters;
}
const NoiseModel& VirtualVn100::noise_model() const noexcept {
    return impl_->model;
}
const SimOptions& VirtualVn100::options() const noexcept {
    return impl_->opts;
}
std::string VirtualVn100::model() const {
    return "VN-100T";
}
std::uint32_t VirtualVn100::hardware_revision() const noexcept {
    return 4;
}
std::string VirtualVn100::serial_number() const {
    return impl_->serial;
}
std::string VirtualVn100::firmware_version() const {
    return "2.1.0.0";
}
std::string VirtualVn100::user_tag() const {
    return impl_->cur.user_tag;
}

}  // namespace imuwb::sim
