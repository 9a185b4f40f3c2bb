// A session spilled to files (SessionBuilder::spill_above, set by IMUWB_SPILL_MB) is analysed
// to the same result, digit for digit, as one held in memory: a simulated 800 Hz binary
// recording (the unit's packets, as a day at 800 Hz is) of several of the reader's 8 MiB parts.
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "imuwb/pipeline/analyze.hpp"
#include "imuwb/pipeline/json.hpp"
#include "imuwb/session/reader.hpp"
#include "imuwb/sim/offline.hpp"
#include "test_data.hpp"

namespace {

// Sets an environment variable for the scope of one load.
class ScopedEnv {
  public:
    ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
    ~ScopedEnv() { ::unsetenv(name_); }
    ScopedEnv(const ScopedEnv&) = delete;
    ScopedEnv& operator=(const ScopedEnv&) = delete;

  private:
    const char* name_;
};

}  // namespace

TEST(SpilledSession, IsAnalysedExactlyAsOneHeldInMemory) {
    const auto dir = imuwb::test::scratch_dir("spill_analyze");
    const auto path = dir / "binary800.imuwb";
    imuwb::sim::SimOptions o;
    o.async_type = "OFF";
    o.baud = 921600;
    o.binary_outputs[0] = "1,1,01,0521";  // 800 Hz: TimeStartup, AngularRate, Accel, MagPres
    const auto sim = imuwb::sim::write_simulated_session(path, o, 300.0);
    ASSERT_TRUE(sim.ok()) << sim.message;
    ASSERT_GT(sim.bytes, std::uint64_t{3} * (8u << 20)) << "several of the reader's parts";

    auto plain = imuwb::session::load_session(path);
    ASSERT_TRUE(plain.ok()) << plain.message;
    imuwb::session::LoadResult spilled;
    {
        ScopedEnv mb("IMUWB_SPILL_MB", "1");
        ScopedEnv where("IMUWB_SPILL_DIR", dir.c_str());
        spilled = imuwb::session::load_session(path);
    }
    ASSERT_TRUE(spilled.ok()) << spilled.message;
    const auto& a = plain.session;
    const auto& b = spilled.session;
    ASSERT_EQ(a.size(), b.size());
    EXPECT_GT(a.size(), 230000u);
    EXPECT_EQ(a.time_s, b.time_s);
    ASSERT_EQ(a.channels.size(), b.channels.size());
    std::size_t mapped = 0;
    for (std::size_t c = 0; c < a.channels.size(); ++c) {
        EXPECT_FALSE(a.channels[c].values.is_mapped());
        mapped += b.channels[c].values.is_mapped() ? 1 : 0;
        EXPECT_EQ(a.channels[c].values.to_vector(), b.channels[c].values.to_vector())
            << a.channels[c].name;
    }
    EXPECT_EQ(mapped, b.channels.size()) << "every column read from its file";
    EXPECT_EQ(imuwb::pipeline::to_json(a.report).dump(), imuwb::pipeline::to_json(b.report).dump());

    imuwb::pipeline::AnalyzeOptions opt;
    const auto ra = imuwb::pipeline::analyze(a, opt);
    const auto rb = imuwb::pipeline::analyze(b, opt);
    ASSERT_EQ(ra.status, imuwb::Status::Ok) << ra.message;
    ASSERT_EQ(rb.status, imuwb::Status::Ok) << rb.message;
    EXPECT_EQ(imuwb::pipeline::to_json(ra).dump(), imuwb::pipeline::to_json(rb).dump());
}

// A spill folder that cannot take the files: the load fails with a message naming it, and
// nothing crashes (the spill runs in the reader's worker threads).
TEST(SpilledSession, AFolderThatCannotTakeTheFilesIsAnErrorNamingIt) {
    const auto dir = imuwb::test::scratch_dir("spill_unwritable");
    const auto path = dir / "ymr.imuwb";
    imuwb::sim::SimOptions o;
    o.rate_hz = 200;
    o.baud = 921600;
    const auto sim = imuwb::sim::write_simulated_session(path, o, 300.0);  // 3 MB of columns
    ASSERT_TRUE(sim.ok()) << sim.message;
    ScopedEnv mb("IMUWB_SPILL_MB", "1");
    ScopedEnv where("IMUWB_SPILL_DIR", "/nonexistent/imuwb-spill");
    const auto r = imuwb::session::load_session(path);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message.find("/nonexistent/imuwb-spill"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find(path.string()), std::string::npos) << r.message;
}
