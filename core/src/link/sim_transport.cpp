// Transport to the in-process simulated VN-100 ("sim:vn100"): a sim::VirtualVn100 advanced in
// real time by a timer of the link thread. A host rate that differs from the device's baud
// garbles the bytes both ways, as on a real UART, so auto-baud works the same as on a port.
#include <chrono>
#include <thread>

#include <QTimer>

#include "imuwb/sim/virtual_vn100.hpp"
#include "transport.hpp"

namespace imuwb::link::detail {

namespace {

using Clock = std::chrono::steady_clock;

std::string garble(std::string bytes) {
    for (char& c : bytes) {
        const auto b = static_cast<unsigned char>(c);
        c = static_cast<char>(static_cast<unsigned char>(((b << 3) | (b >> 5)) ^ 0xA5));
    }
    return bytes;
}

class SimTransport final : public Transport {
  public:
    explicit SimTransport(const LinkOptions& options)
        : tick_ms_(options.sim_tick_ms > 0 ? options.sim_tick_ms : 5),
          device_(sim::SimOptions{}),
          timer_(this) {
        timer_.setInterval(tick_ms_);
        connect(&timer_, &QTimer::timeout, this, [this] {
            step();
            if (!pending_.isEmpty()) emit readyRead();
        });
    }

    bool open(std::uint32_t baud, LinkError&) override {
        baud_ = baud;
        open_ = true;
        last_ = Clock::now();
        pending_.clear();
        device_.read();  // what it sent while nobody listened is lost, as on a wire
        timer_.start();
        return true;
    }
    void close() override {
        open_ = false;
        timer_.stop();
        pending_.clear();
    }
    bool isOpen() const override { return open_; }
    bool setBaud(std::uint32_t baud, QString&) override {
        step();
        baud_ = baud;
        return true;
    }
    std::uint32_t baud() const override { return baud_; }
    bool write(std::string_view bytes) override {
        if (!open_) return false;
        step();
        if (baud_ == device_.baud())
            device_.write(bytes);
        else
            device_.write(garble(std::string(bytes)));
        return true;
    }
    QByteArray readAll() override {
        step();
        QByteArray out;
        out.swap(pending_);
        return out;
    }
    bool waitForData(int ms) override {
        const auto deadline = Clock::now() + std::chrono::milliseconds(ms);
        for (;;) {
            step();
            if (!pending_.isEmpty()) return true;
            if (Clock::now() >= deadline) return false;
            std::this_thread::sleep_for(std::chrono::milliseconds(std::min(tick_ms_, 2)));
        }
    }
    void discardInput() override {
        step();
        pending_.clear();
    }
    QString portName() const override { return kSimulatedPort; }

  private:
    void step() {
        if (!open_) return;
        const auto now = Clock::now();
        const auto dt = std::chrono::duration_cast<std::chrono::nanoseconds>(now - last_);
        last_ = now;
        if (dt.count() > 0) device_.advance(dt);
        if (!device_.has_output()) return;
        std::string out = device_.read();
        if (baud_ != device_.baud()) out = garble(std::move(out));
        pending_.append(out.data(), static_cast<qsizetype>(out.size()));
    }

    int tick_ms_;
    sim::VirtualVn100 device_;
    QTimer timer_;
    QByteArray pending_;
    Clock::time_point last_ = Clock::now();
    std::uint32_t baud_ = 115200;
    bool open_ = false;
};

}  // namespace

std::unique_ptr<Transport> makeSimTransport(const LinkOptions& options) {
    return std::make_unique<SimTransport>(options);
}

}  // namespace imuwb::link::detail
