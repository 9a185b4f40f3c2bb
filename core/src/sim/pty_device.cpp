// A VirtualVn100 on a pseudo-terminal, paced in real time (pty_device.hpp).
#include "imuwb/sim/pty_device.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <deque>
#include <filesystem>
#include <system_error>
#include <thread>

#include "pty_speed.hpp"

namespace imuwb::sim {

namespace fs = std::filesystem;

struct PtyDevice::State {
    std::optional<fs::path> symlink;
    int master = -1;
    std::string slave;
    bool plugged = false;
    bool stalled = false;
    bool unplugged_by_fault = false;
    std::thread worker;
    std::atomic<bool> stop{false};
    std::atomic<bool> running{false};
    std::uint32_t host_baud = 0;
    std::uint64_t garbled = 0;
    std::deque<OutputChunk> pending;  // not yet written to the master
    double credit = 0;                // bytes the UART may send now
    std::uint64_t garble_state = 0x853C49E6748FEA9Bull;
};

namespace {

// A receiver at the wrong rate sees a different number of bytes, none of them meaningful:
// deterministic bytes in 0x80..0xFF (never '$' or 0xFA, so nothing can frame), about
// n * to_baud / from_baud of them.
std::string garble(std::string_view in, std::uint32_t from_baud, std::uint32_t to_baud,
                   std::uint64_t& state) {
    std::string out;
    const double ratio = from_baud > 0 && to_baud > 0
                             ? static_cast<double>(to_baud) / static_cast<double>(from_baud)
                             : 1.0;
    double acc = 0;
    for (char c : in) {
        state =
            state * 6364136223846793005ull + static_cast<unsigned char>(c) + 1442695040888963407ull;
        acc += ratio;
        while (acc >= 1.0) {
            acc -= 1.0;
            auto b = static_cast<unsigned char>(0x80u | static_cast<unsigned>(state >> 57));
            if (b == 0xFA) b = 0xFE;
            out.push_back(static_cast<char>(b));
            state = state * 6364136223846793005ull + 1442695040888963407ull;
        }
    }
    return out;
}

void point_symlink(const fs::path& link, const std::string& target) {
    const fs::path tmp = link.string() + ".tmp";
    std::error_code ec;
    fs::remove(tmp, ec);
    fs::create_symlink(target, tmp, ec);
    if (ec) throw std::system_error(ec, "cannot create the symbolic link " + tmp.string());
    fs::rename(tmp, link, ec);
    if (ec) throw std::system_error(ec, "cannot rename the symbolic link to " + link.string());
}

}  // namespace

PtyDevice::PtyDevice(SimOptions opts, std::optional<fs::path> symlink)
    : device_(std::move(opts)), st_(std::make_unique<State>()) {
    st_->symlink = std::move(symlink);
    std::lock_guard lock(mutex_);
    open_pty();
}

PtyDevice::~PtyDevice() {
    stop();
    std::lock_guard lock(mutex_);
    close_master();
    if (st_->symlink) {
        std::error_code ec;
        if (fs::is_symlink(*st_->symlink, ec)) fs::remove(*st_->symlink, ec);
    }
}

void PtyDevice::open_pty() {
    int master = -1, slave = -1;
    char name[256] = {};
    if (::openpty(&master, &slave, name, nullptr, nullptr) != 0)
        throw std::system_error(errno, std::generic_category(), "openpty");
    // Raw 8N1 at the device's rate (set through the master, it is the slave's termios).
    if (!detail::tty_make_raw(master, device_.baud())) {
        const int e = errno;
        ::close(master);
        ::close(slave);
        throw std::system_error(e, std::generic_category(), "setting the pseudo-terminal raw");
    }
    ::close(slave);  // the host opens it; until then the master reads EIO / polls POLLHUP
    ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
    ::fcntl(master, F_SETFD, FD_CLOEXEC);
    st_->master = master;
    st_->slave = name;
    st_->plugged = true;
    st_->pending.clear();
    st_->credit = 0;
    if (st_->symlink) point_symlink(*st_->symlink, st_->slave);
}

void PtyDevice::close_master() {
    if (st_->master >= 0) ::close(st_->master);
    // The port's name goes away with the device, as /dev/ttyUSB0 does on an unplug. (Left in
    // place, the link pointed at a freed /dev/pts/N that the kernel gave to the next pty: a
    // reconnecting link in one test opened another test's simulator and stole its bytes.)
    if (st_->symlink) {
        std::error_code ec;
        std::filesystem::remove(*st_->symlink, ec);
    }
    st_->master = -1;
    st_->plugged = false;
    st_->pending.clear();
}

void PtyDevice::start() {
    if (st_->running.exchange(true)) return;
    st_->stop = false;
    st_->worker = std::thread([this] { run(); });
}

void PtyDevice::stop() {
    st_->stop = true;
    if (st_->worker.joinable()) st_->worker.join();
    st_->running = false;
}

bool PtyDevice::running() const noexcept {
    return st_->running;
}

std::string PtyDevice::path() const {
    std::lock_guard lock(mutex_);
    return st_->symlink ? st_->symlink->string() : st_->slave;
}

std::string PtyDevice::slave_path() const {
    std::lock_guard lock(mutex_);
    return st_->slave;
}

void PtyDevice::unplug() {
    std::lock_guard lock(mutex_);
    close_master();
}

void PtyDevice::replug() {
    std::lock_guard lock(mutex_);
    if (!st_->plugged) open_pty();
}

bool PtyDevice::plugged() const {
    std::lock_guard lock(mutex_);
    return st_->plugged;
}

void PtyDevice::set_stalled(bool on) {
    std::lock_guard lock(mutex_);
    st_->stalled = on;
    device_.set_silenced(on);
}

std::uint32_t PtyDevice::host_baud() const {
    std::lock_guard lock(mutex_);
    return st_->host_baud;
}

std::uint64_t PtyDevice::garbled_bytes() const {
    std::lock_guard lock(mutex_);
    return st_->garbled;
}

void PtyDevice::run() {
    using clock = std::chrono::steady_clock;
    auto last = clock::now();
    char buf[4096];
    while (!st_->stop) {
        int fd = -1;
        {
            std::lock_guard lock(mutex_);
            fd = st_->master;
        }
        if (fd >= 0) {
            pollfd p{fd, POLLIN, 0};
            ::poll(&p, 1, 2);
        } else {
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        std::lock_guard lock(mutex_);
        const auto t = clock::now();
        const auto dt = std::chrono::duration_cast<std::chrono::nanoseconds>(t - last);
        last = t;
        auto& st = *st_;
        bool host_open = false;
        if (st.plugged) {
            if (const auto hb = detail::tty_speed(st.master)) st.host_baud = hb;
            // Host -> device.
            while (true) {
                const ssize_t n = ::read(st.master, buf, sizeof buf);
                if (n <= 0) break;
                const std::string_view in(buf, static_cast<std::size_t>(n));
                if (st.host_baud == device_.baud()) {
                    device_.write(in);
                } else {
                    const auto g = garble(in, st.host_baud, device_.baud(), st.garble_state);
                    st.garbled += in.size();
                    device_.write(g);
                }
            }
            pollfd p{st.master, POLLOUT, 0};
            host_open = ::poll(&p, 1, 0) >= 0 && (p.revents & POLLHUP) == 0;
        }
        device_.advance(dt);
        for (auto& c : device_.read_chunks())
            if (st.plugged && host_open) st.pending.push_back(std::move(c));
        // Disconnect fault: the device disappears and returns.
        if (!device_.connected() && st.plugged) {
            close_master();
            st.unplugged_by_fault = true;
        } else if (device_.connected() && !st.plugged && st.unplugged_by_fault) {
            st.unplugged_by_fault = false;
            try {
                open_pty();
            } catch (const std::exception&) {
                // Try again on the next round.
                st.unplugged_by_fault = true;
            }
        }
        if (!st.plugged || st.stalled) continue;
        // Device -> host, at most baud / 10 bytes per second.
        const double rate = static_cast<double>(device_.baud()) / 10.0;
        st.credit =
            std::min(st.credit + rate * static_cast<double>(dt.count()) * 1e-9, rate * 0.05);
        while (!st.pending.empty() && st.credit >= 1.0) {
            auto& c = st.pending.front();
            const auto n =
                std::min<std::size_t>(c.bytes.size(), static_cast<std::size_t>(st.credit));
            std::string chunk = c.bytes.substr(0, n);
            const bool wrong_baud = c.baud != st.host_baud;
            if (wrong_baud) {
                st.garbled += chunk.size();
                chunk = garble(chunk, c.baud, st.host_baud, st.garble_state);
            }
            const ssize_t w = chunk.empty() ? 0 : ::write(st.master, chunk.data(), chunk.size());
            if (w < 0 && errno == EAGAIN) break;  // the host is not reading: keep it
            std::size_t done = n;
            if (!wrong_baud && w >= 0 && static_cast<std::size_t>(w) < n)
                done = static_cast<std::size_t>(w);
            if (done == 0) break;
            st.credit -= static_cast<double>(done);
            c.bytes.erase(0, done);
            if (c.bytes.empty()) st.pending.pop_front();
        }
        if (st.pending.size() > 4096) st.pending.clear();  // nobody reads: a real UART drops it
    }
}

}  // namespace imuwb::sim
