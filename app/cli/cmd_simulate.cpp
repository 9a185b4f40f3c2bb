// imuwb simulate: the virtual VN-100 on a pseudo-terminal, or offline into a session file.
#include <atomic>
#include <chrono>
#include <csignal>
#include <ostream>
#include <thread>

#include "args.hpp"
#include "cmd_decls.hpp"
#include "imuwb/sim/offline.hpp"
#include "imuwb/sim/pty_device.hpp"
#include "table.hpp"

namespace imuwb::cli {

const char* const kSimulateUsage =
    "Usage: imuwb simulate [--link PATH] [--rate HZ] [--baud B] [--type YMR] [--profile vn100]\n"
    "                      [--seed S] [--noise OVERRIDES] [--faults SPEC] [--duration S]\n"
    "       imuwb simulate --duration S --out FILE.imuwb [--rate HZ] [--type T] [--seed S] ...\n\n"
    "A virtual VN-100. Without --out it opens a pseudo-terminal, prints its path and a 'ready'\n"
    "line, and behaves like the sensor until SIGINT/SIGTERM or --duration: register reads and\n"
    "writes (identity, baud, async type and rate, protocol control, binary outputs), $VNASY,\n"
    "$VNWNV, $VNRST, $VNRFS, $VNBOM, $VNERR for bad commands, the baud budget, and async output\n"
    "with a noise model per axis (white noise N, bias instability B, rate random walk K,\n"
    "quantization Q) on gravity at a fixed tilt and the Earth field. A host that opens the port\n"
    "at another speed than the device's sees garbled bytes. With --out it writes a session file\n"
    "in simulated time (byte-identical for the same options), as fast as possible.\n\n"
    "  --link PATH        also create a symbolic link PATH to the pseudo-terminal\n"
    "  --rate HZ          async output rate at power-up (1 2 4 5 10 20 25 40 50 100 200; 40)\n"
    "  --baud B           serial rate at power-up (9600 ... 921600; default: 115200, or the\n"
    "                     slowest higher rate that carries the output, printed)\n"
    "  --type T           async output type (YPR QTN QMR MAG ACC GYR MAR YMR YBA YIA IMU DTV\n"
    "                     or OFF; YMR)\n"
    "  --profile NAME     datasheet profile for the noise figures (vn100)\n"
    "  --seed S           random seed (1); the same seed gives the same bytes\n"
    "  --noise LIST       overrides, e.g. gyro.N=6e-5,accel.B=4e-4,gyro_z.bias=1e-3,roll_deg=5,\n"
    "                     pitch_deg=-2,yaw_deg=30,temp=25,temp_drift=0.5 (SI units); motion\n"
    "                     and distortion: tumble=DEG_S (turns through every direction),\n"
    "                     hard_x_uT=.., soft_xy=.. (magnetometer hard/soft iron), warmup=C,\n"
    "                     warmup_tau=S, gyro.tc=.. (bias per degC)\n"
    "  --faults SPEC      corrupt=P,garbage=P,drop=P (per line), stall=AFTER:FOR,\n"
    "                     disconnect=AFTER:FOR (seconds of device time)\n"
    "  --crc16-code N     the register 30 SerialChecksum value this firmware takes as CRC-16:\n"
    "                     2 (VNPL, UM004; default) or 3 (VNSDK); the other is taken as 8-bit\n"
    "  --binary REG       binary output 1 at power-up, as register 75's values: \"1,1,01,0521\"\n"
    "                     is 800 Hz of TimeStartup, AngularRate, Accel, MagPres (with\n"
    "                     --type OFF for binary alone)\n"
    "  --duration S       stop after S seconds (required with --out)\n"
    "  --out FILE         offline: write a session file instead of opening a pseudo-terminal\n";

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) {
    g_stop = true;
}

void print_counters(std::ostream& out, const sim::SimCounters& c) {
    out << "async lines " << c.async_lines << ", binary packets " << c.binary_packets
        << ", replies " << c.replies << " (errors " << c.errors << "), corrupted " << c.corrupted
        << ", garbage bursts " << c.garbage_bursts << " (" << c.garbage_bytes << " bytes), dropped "
        << c.dropped << ", over budget " << c.over_budget << ", disconnects " << c.disconnects
        << "\n";
}

}  // namespace

int cmd_simulate(const std::vector<std::string>& argv, Io& io) {
    const Args args(argv, {});
    args.allow_only({"link", "rate", "baud", "type", "profile", "seed", "noise", "faults",
                     "crc16-code", "duration", "out", "binary"});
    if (!args.positional().empty())
        throw std::invalid_argument("takes no positional arguments (got '" + args.positional()[0] +
                                    "')");
    sim::SimOptions opts;
    opts.profile = args.value_or("profile", "vn100");
    if (auto r = args.number("rate")) opts.rate_hz = *r;
    const auto baud = args.number("baud");
    if (baud) {
        if (*baud < 0 || *baud > 4e9) throw std::invalid_argument("--baud: out of range");
        opts.baud = static_cast<std::uint32_t>(*baud);
    }
    opts.async_type = args.value_or("type", "YMR");
    if (auto b = args.value("binary")) opts.binary_outputs[0] = *b;
    if (auto s = args.number("seed")) {
        if (*s < 0 || *s != static_cast<double>(static_cast<std::uint64_t>(*s)))
            throw std::invalid_argument("--seed: expected a non-negative integer");
        opts.seed = static_cast<std::uint64_t>(*s);
    }
    opts.faults = sim::parse_faults(args.value_or("faults", ""));
    if (auto c = args.number("crc16-code")) {
        if (*c != 2 && *c != 3) throw std::invalid_argument("--crc16-code: expected 2 or 3");
        opts.crc16_serial_checksum = static_cast<std::uint8_t>(*c);
    }
    if (auto n = args.value("noise")) {
        auto m = sim::noise_model_for_profile(opts.profile);
        sim::apply_overrides(m, *n);
        opts.model = m;
    }
    // No --baud: the slowest standard rate from the factory 115200 up that carries the output
    // (YMR at 200 Hz needs 460800), said on the first line printed.
    std::string baud_note;
    if (!baud) {
        if (const auto b = sim::slowest_fitting_baud(opts); b != 0 && b != opts.baud) {
            baud_note = " (chosen: 115200 does not carry " + opts.async_type + " at " +
                        num(opts.rate_hz) + " Hz; give --baud to choose)";
            opts.baud = b;
        }
    }
    { sim::VirtualVn100 check(opts); }  // bad options are usage errors (exit 2), named clearly
    const auto duration = args.number("duration");
    if (duration && !(*duration > 0)) throw std::invalid_argument("--duration: must be > 0");

    if (auto out = args.value("out")) {
        if (!duration) throw std::invalid_argument("--out needs --duration S");
        if (args.value("link")) throw std::invalid_argument("--link and --out exclude each other");
        const auto t0 = std::chrono::steady_clock::now();
        const auto r = sim::write_simulated_session(*out, opts, *duration);
        if (!r.ok()) {
            io.err << "imuwb simulate: " << r.message << "\n";
            return kExitFailure;
        }
        const double secs =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        io.out << *out << ": " << num(r.duration_s) << " s simulated, " << r.records << " records, "
               << r.bytes << " bytes, in " << num(secs, 3) << " s\n";
        print_counters(io.out, r.counters);
        return kExitOk;
    }

    std::optional<std::filesystem::path> link;
    if (auto l = args.value("link")) link = *l;
    sim::PtyDevice dev(opts, link);
    g_stop = false;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    struct sigaction old_int {
    }, old_term{};
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    dev.start();
    io.out << dev.with_device([](sim::VirtualVn100& d) {
        return d.model() + " serial " + d.serial_number() + ", " + d.async_type() + " at " +
               num(d.async_rate_hz()) + " Hz, " + std::to_string(d.baud()) + " baud";
    }) << baud_note
           << "\n";
    io.out << "pty: " << dev.slave_path() << "\n";
    if (link) io.out << "link: " << link->string() << "\n";
    io.out << "ready" << std::endl;
    const auto t0 = std::chrono::steady_clock::now();
    while (!g_stop) {
        if (duration &&
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >=
                *duration)
            break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    dev.stop();
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
    io.out << "stopped; ";
    dev.with_device([&io](sim::VirtualVn100& d) {
        print_counters(io.out, d.counters());
        return 0;
    });
    return kExitOk;
}

}  // namespace imuwb::cli
