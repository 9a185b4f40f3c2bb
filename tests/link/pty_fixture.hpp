#pragma once
// A VirtualVn100 on a real pseudo-terminal (sim::PtyDevice) whose emitted async lines are
// collected, plus a Link with short test timeouts.
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "imuwb/session/reader.hpp"
#include "imuwb/sim/pty_device.hpp"
#include "link_test_util.hpp"
#include "test_data.hpp"

namespace imuwb::link::test {

inline LinkOptions fastOptions() {
    LinkOptions o;
    o.listen_ms = 100;
    o.probe_wait_ms = 80;
    o.probe_attempts = 2;
    o.command_timeout_ms = 400;
    o.stall_timeout_ms = 600;
    o.reconnect_interval_ms = 150;
    o.health_interval_ms = 200;
    return o;
}

class EmittedLines {
  public:
    void add(std::string_view l) {
        std::lock_guard lock(mu_);
        lines_.emplace_back(l);
    }
    std::vector<std::string> snapshot() const {
        std::lock_guard lock(mu_);
        return lines_;
    }

  private:
    mutable std::mutex mu_;
    std::vector<std::string> lines_;
};

struct PtyRig {
    std::filesystem::path dir;
    std::unique_ptr<sim::PtyDevice> dev;
    std::shared_ptr<EmittedLines> emitted = std::make_shared<EmittedLines>();

    PtyRig(const std::string& name, sim::SimOptions opts) {
        dir = ::imuwb::test::scratch_dir("link/" + name);
        dev = std::make_unique<sim::PtyDevice>(std::move(opts), dir / "vn100");
        auto e = emitted;
        dev->with_device([e](sim::VirtualVn100& d) {
            d.set_line_observer([e](std::string_view l) { e->add(l); });
            return 0;
        });
        dev->start();
    }
    ~PtyRig() { dev->stop(); }
    QString port() const { return QString::fromStdString(dev->path()); }
};

// Opens `port` at 115200 baud and waits until the link streams (or reports an error).
inline bool openAndStream(Link& link, Recorder& rec, const QString& port) {
    link.open(port, 115200);
    return waitUntil([&] { return rec.streaming() || !rec.errors.empty(); }, 8000) &&
           rec.streaming();
}

// The data records (Line records and the bytes of Bytes records) and markers of a session file.
struct FileContents {
    std::vector<std::string> lines;  // Line records (without CR LF)
    std::vector<std::string> markers;
    std::string received;  // every received byte in order
    bool closed_cleanly = false;
    std::string error;
};

inline FileContents readSessionFile(const std::filesystem::path& p) {
    FileContents fc;
    session::SessionFileInfo info;
    session::LoadReport report;
    const auto r = session::read_session_records(
        p,
        [&](const session::format::Record& rec, std::uint64_t) {
            if (rec.kind == session::format::RecordKind::Line) fc.lines.push_back(rec.data);
            if (rec.kind == session::format::RecordKind::Marker)
                fc.markers.push_back(rec.data + " " + std::string(rec.marker_json));
            fc.received += session::format::received_bytes(rec);
            return true;
        },
        info, report);
    fc.closed_cleanly = info.closed_cleanly;
    fc.error = r.message;
    return fc;
}

// The async lines of a recording (its $VN<code> lines, not command replies).
inline std::vector<std::string> asyncLines(const std::vector<std::string>& lines,
                                           const std::string& code = "YMR") {
    std::vector<std::string> out;
    for (const auto& l : lines)
        if (l.rfind("$VN" + code + ",", 0) == 0) out.push_back(l);
    return out;
}

}  // namespace imuwb::link::test
