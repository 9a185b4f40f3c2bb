#pragma once
// A VirtualVn100 on a real pseudo-terminal, paced in real time by its own std::thread.
// The host opens path() like a serial port. The master is in raw mode; the speed the host set on
// the slave (read with tcgetattr on the master, which on Linux reports the slave's termios) is
// compared with the device's baud: when they differ, bytes are garbled deterministically in both
// directions, as on a UART at the wrong rate. Output is throttled to baud/10 bytes per second.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "imuwb/sim/virtual_vn100.hpp"

namespace imuwb::sim {

class PtyDevice {
  public:
    // Opens the pseudo-terminal at once (throws std::system_error naming openpty / the symlink).
    // `symlink`: also create (or replace) this symbolic link to the slave.
    explicit PtyDevice(SimOptions opts, std::optional<std::filesystem::path> symlink = {});
    ~PtyDevice();  // stop(), removes the symlink
    PtyDevice(const PtyDevice&) = delete;
    PtyDevice& operator=(const PtyDevice&) = delete;

    void start();
    void stop();  // bounded (the worker wakes at least every 5 ms), joins
    bool running() const noexcept;

    std::string path() const;        // the symlink when given, else the slave (/dev/pts/N)
    std::string slave_path() const;  // always /dev/pts/N (changes on replug)

    template <class F>
    auto with_device(F&& f) {
        std::lock_guard<std::mutex> lock(mutex_);
        return f(device_);
    }

    // Closes the master: the host's reads see EIO / hang-up. replug() opens a new pseudo-terminal
    // and re-points the symlink (the device "returns"). The device keeps its state (like a cable
    // pulled, not a power cycle).
    void unplug();
    void replug();
    bool plugged() const;
    void set_stalled(bool on);  // no output while stalled (commands are still read and queued)

    // Host speed last read from the slave's termios (0 before the first read).
    std::uint32_t host_baud() const;
    std::uint64_t garbled_bytes() const;  // bytes garbled by a baud mismatch, both directions

  private:
    struct State;
    mutable std::mutex mutex_;  // guards device_ and the fields in State
    VirtualVn100 device_;
    std::unique_ptr<State> st_;
    void run();
    void open_pty();      // mutex_ held
    void close_master();  // mutex_ held
};

}  // namespace imuwb::sim
