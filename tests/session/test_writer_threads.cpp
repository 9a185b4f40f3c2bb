// SessionWriter used from several threads, as the serial link does: a receiving thread writes
// and flushes while the writer's own flusher thread writes in the background.
#include <atomic>
#include <chrono>
#include <future>
#include <thread>

#include <gtest/gtest.h>

#include "imuwb/session/reader.hpp"
#include "imuwb/session/writer.hpp"
#include "test_data.hpp"

using namespace imuwb::session;

namespace {
const std::string kLine =
    "$VNYMR,-165.515,+001.234,-002.567,+0.2115,-0.0497,+0.4172,+00.294,-00.185,-09.790,"
    "+00.000364,-00.000212,-00.000551*6B";
}  // namespace

// Reported by the link helper (found as a permanent hang in the unplug test): flush() took
// io_mu_ while holding mu_, and the flusher thread took mu_ while holding io_mu_, so a flush()
// during a background write deadlocked both threads; the two also raced on the spare buffer.
TEST(SessionWriterThreads, FlushWhileTheFlusherWritesNeitherDeadlocksNorLosesLines) {
    const auto path = imuwb::test::scratch_dir("session_writer_threads") / "t.imuwb";
    SessionWriter w;
    WriterOptions o;
    o.flush_interval = std::chrono::milliseconds(1);  // the flusher runs almost all the time
    o.sync = false;
    w.open(path, {}, o);
    constexpr int kLines = 20000;
    auto writer = std::async(std::launch::async, [&] {
        for (int i = 0; i < kLines; ++i) {
            w.write_line(1000 + i, kLine);
            if (i % 7 == 0) w.flush();
        }
    });
    ASSERT_EQ(writer.wait_for(std::chrono::seconds(60)), std::future_status::ready)
        << "writer threads deadlocked";
    writer.get();
    w.close();

    SessionFileInfo info;
    LoadReport report;
    std::int64_t expect = 1000;
    std::uint64_t n = 0;
    const auto rr = read_session_records(
        path,
        [&](const format::Record& rec, std::uint64_t) {
            EXPECT_EQ(rec.time_ns, expect++);
            EXPECT_EQ(rec.data, kLine);
            ++n;
            return true;
        },
        info, report);
    ASSERT_EQ(rr.status, imuwb::Status::Ok) << rr.message;
    EXPECT_EQ(n, static_cast<std::uint64_t>(kLines));
    EXPECT_TRUE(info.closed_cleanly);
}
