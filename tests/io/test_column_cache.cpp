// The column cache (session/column_cache.hpp) and open_session's use of it (io/open.hpp): a
// session read from its cache must be the session decoded from its source, field for field and
// NaN for NaN; a cache made from anything else, or damaged, is never used.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "column_compare.hpp"
#include "imuwb/io/open.hpp"
#include "imuwb/session/column_cache.hpp"
#include "test_data.hpp"

using namespace imuwb::session;
using imuwb::io::open_session;
using imuwb::io::OpenOptions;
namespace fs = std::filesystem;

namespace {

using imuwb::test::same_samples;

// Everything a loader fills in, but the cache's own note.
void expect_same_session(const Session& a, const Session& b) {
    EXPECT_EQ(a.source_path, b.source_path);
    ASSERT_EQ(a.time_s.size(), b.time_s.size());
    for (std::size_t i = 0; i < a.time_s.size(); ++i)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(a.time_s[i]),
                  std::bit_cast<std::uint64_t>(b.time_s[i]))
            << "time " << i;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.rate_hz), std::bit_cast<std::uint64_t>(b.rate_hz));
    ASSERT_EQ(a.channels.size(), b.channels.size());
    for (std::size_t c = 0; c < a.channels.size(); ++c) {
        EXPECT_EQ(a.channels[c].name, b.channels[c].name);
        EXPECT_EQ(a.channels[c].quantity, b.channels[c].quantity);
        EXPECT_EQ(a.channels[c].unit, b.channels[c].unit);
        EXPECT_TRUE(same_samples(a.channels[c].values, b.channels[c].values)) << a.channels[c].name;
    }
    EXPECT_EQ(a.device.model, b.device.model);
    EXPECT_EQ(a.device.hardware_revision, b.device.hardware_revision);
    EXPECT_EQ(a.device.serial, b.device.serial);
    EXPECT_EQ(a.device.firmware, b.device.firmware);
    EXPECT_EQ(a.metadata, b.metadata);
    EXPECT_EQ(a.report.loader, b.report.loader);
    EXPECT_EQ(a.report.clock, b.report.clock);
    EXPECT_EQ(a.report.warnings, b.report.warnings);
    EXPECT_EQ(a.report.lines_total, b.report.lines_total);
    EXPECT_EQ(a.report.lines_good, b.report.lines_good);
    EXPECT_EQ(a.report.lines_bad, b.report.lines_bad);
    EXPECT_EQ(a.report.gaps, b.report.gaps);
    EXPECT_EQ(a.report.missing_samples, b.report.missing_samples);
    EXPECT_EQ(a.report.duplicates, b.report.duplicates);
    EXPECT_EQ(a.report.non_monotonic, b.report.non_monotonic);
    EXPECT_EQ(a.report.closed_cleanly, b.report.closed_cleanly);
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A session with every kind of field: float and double columns, NaN where a channel is absent,
// subnormals and infinities, nested metadata, warnings, and an unclean close.
Session sample_session() {
    Session s;
    s.source_path = "/somewhere/run.imuwb";
    s.rate_hz = 200.0;
    const std::size_t n = 3000;
    std::vector<float> gx(n), temp(n);
    std::vector<double> ax(n);
    for (std::size_t i = 0; i < n; ++i) {
        s.time_s.push_back(0.005 * static_cast<double>(i) + 1e-9 * static_cast<double>(i % 7));
        gx[i] = static_cast<float>(1e-3 * std::sin(0.01 * static_cast<double>(i)));
        ax[i] = i % 11 == 0 ? kNaN : -9.80665 + 1e-7 * static_cast<double>(i);
        temp[i] = i < 100 ? std::numeric_limits<float>::quiet_NaN() : 25.5f;
    }
    ax[5] = std::numeric_limits<double>::denorm_min();
    ax[6] = -std::numeric_limits<double>::infinity();
    s.channels.push_back({"gyro_x", Quantity::AngularRate, "rad/s", Column(std::move(gx))});
    s.channels.push_back({"accel_x", Quantity::SpecificForce, "m/s^2", Column(std::move(ax))});
    s.channels.push_back({"temperature", Quantity::Temperature, "degC", Column(std::move(temp))});
    s.channels.push_back({"empty", Quantity::Other, "", Column(std::vector<double>(n, kNaN))});
    s.device = {"VN-100T", "2", "0100012345", "2.1.0.0"};
    s.metadata = {{"config", {{"rate_hz", 200}, {"async_type", "YMR"}}},
                  {"markers", {{{"type", "tap"}, {"line", 12}, {"time_ns", -5}}}},
                  {"ratio", 0.1},
                  {"utf8", "\xc2\xb5T"}};
    s.report.loader = "imuwb-session";
    s.report.clock = "host-monotonic";
    s.report.warnings = {"/somewhere/run.imuwb:12: bad checksum", "another"};
    s.report.lines_total = 3010;
    s.report.lines_good = 3000;
    s.report.lines_bad = 10;
    s.report.gaps = 2;
    s.report.missing_samples = 7;
    s.report.duplicates = 1;
    s.report.non_monotonic = 3;
    s.report.closed_cleanly = false;
    return s;
}

CacheKey some_key() {
    CacheKey k;
    k.size = 123456789;
    k.mtime_ns = 1766400000123456789;
    k.inode = 42;
    k.ends_hash = 0xfedcba9876543210ull;
    k.options = "decoders=abc;format=imuwb-session";
    return k;
}

std::string bytes_of(const fs::path& p) {
    return imuwb::test::read_file(p);
}

// Replaces the file (a new inode, as every writer of caches does: a file cut in place under a
// live mapping of it would fault the process that maps it).
void put_bytes(const fs::path& p, const std::string& b) {
    const fs::path tmp = p.string() + ".new";
    std::ofstream(tmp, std::ios::binary | std::ios::trunc) << b;
    fs::rename(tmp, p);
}

}  // namespace

TEST(ColumnCache, RoundTripsEveryFieldOfASession) {
    const auto dir = imuwb::test::scratch_dir("column_cache");
    const Session s = sample_session();
    const CacheKey key = some_key();
    ASSERT_EQ(write_column_cache(dir / "c.imuwbcache", s, key), "");
    const CacheRead r = read_column_cache(dir / "c.imuwbcache", &key);
    ASSERT_TRUE(r.ok) << r.why;
    EXPECT_EQ(r.key, key);
    expect_same_session(s, r.session);
    for (const auto& c : r.session.channels)
        EXPECT_TRUE(c.values.is_mapped()) << c.name;  // mapped, not copied
    // Without the time column (the caller holds it), the channels alone.
    const CacheRead nt = read_column_cache(dir / "c.imuwbcache", &key, false);
    ASSERT_TRUE(nt.ok) << nt.why;
    EXPECT_TRUE(nt.session.time_s.empty());
    EXPECT_TRUE(same_samples(nt.session.channels[1].values, s.channels[1].values));
    // Nothing but the cache is left in the folder (the temporary file was renamed).
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir))
        ++files;
    EXPECT_EQ(files, 1u);
    // Every array starts on a page, as a mapping needs.
    EXPECT_EQ(fs::file_size(dir / "c.imuwbcache") % 4096, 0u);
}

TEST(ColumnCache, RefusesACacheOfAnotherSourceOrOptions) {
    const auto dir = imuwb::test::scratch_dir("column_cache");
    const CacheKey key = some_key();
    ASSERT_EQ(write_column_cache(dir / "c.imuwbcache", sample_session(), key), "");
    for (int field = 0; field < 5; ++field) {
        CacheKey other = key;
        if (field == 0) ++other.size;
        if (field == 1) ++other.mtime_ns;
        if (field == 2) ++other.inode;
        if (field == 3) other.ends_hash ^= 1;
        if (field == 4) other.options += ";rate=0x1p+7";
        const CacheRead r = read_column_cache(dir / "c.imuwbcache", &other);
        EXPECT_FALSE(r.ok) << field;
        EXPECT_NE(r.why.find("stale"), std::string::npos) << r.why;
        EXPECT_NE(r.why.find("c.imuwbcache"), std::string::npos) << r.why;
    }
}

TEST(ColumnCache, RefusesADamagedFileNamingWhereAndWhat) {
    const auto dir = imuwb::test::scratch_dir("column_cache");
    const fs::path p = dir / "c.imuwbcache";
    ASSERT_EQ(write_column_cache(p, sample_session(), some_key()), "");
    const std::string good = bytes_of(p);
    struct Case {
        std::string bytes;
        std::string expect;
    };
    std::string magic = good, version = good, header = good, hlen = good;
    magic[0] = 'X';
    version[8] = 9;
    for (std::size_t i = 30; i < 60; ++i)
        header[i] = '\xff';
    hlen[15] = '\x7f';  // a header of 2 GiB
    const std::vector<Case> cases = {
        {"", "shorter than the 24-byte prefix"},
        {good.substr(0, 20), "shorter than the 24-byte prefix"},
        {magic, "byte 0"},
        {version, "byte 8: format version 9"},
        {hlen, "byte 12"},
        {good.substr(0, good.size() - 1), "byte 16"},
        {good + "x", "byte 16"},
        {header, "byte 24"},
    };
    for (const auto& c : cases) {
        put_bytes(p, c.bytes);
        const CacheRead r = read_column_cache(p);
        EXPECT_FALSE(r.ok) << c.expect;
        EXPECT_NE(r.why.find(c.expect), std::string::npos) << r.why;
        EXPECT_EQ(r.why.rfind(p.string(), 0), 0u) << r.why;  // names the file first
    }
    EXPECT_FALSE(read_column_cache(dir / "missing").ok);
    // Any single byte of the prefix and header changed: refused or read whole, never a crash
    // (the sanitizer builds run this too) and never a session of the wrong shape.
    for (std::size_t i = 0; i < std::min<std::size_t>(good.size(), 4096); i += 3) {
        std::string b = good;
        b[i] = static_cast<char>(b[i] ^ 0x5a);
        put_bytes(p, b);
        const CacheRead r = read_column_cache(p);
        if (!r.ok) continue;
        for (const auto& c : r.session.channels)
            ASSERT_EQ(c.values.size(), r.session.time_s.size()) << i;
    }
}

TEST(ColumnCache, WriteRefusesASessionOfColumnsOfUnequalLengths) {
    const auto dir = imuwb::test::scratch_dir("column_cache");
    Session s = sample_session();
    s.channels[1].values.push_back(1.0);
    const std::string err = write_column_cache(dir / "c.imuwbcache", s, some_key());
    EXPECT_NE(err.find("accel_x"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir / "c.imuwbcache"));
    // Metadata that CBOR cannot give back as it was (a NaN) is not cached either.
    Session m = sample_session();
    m.metadata["bad"] = kNaN;
    EXPECT_NE(write_column_cache(dir / "c.imuwbcache", m, some_key()), "");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 0);
}

TEST(ColumnCache, KeyFollowsTheSourcesBytesAndTimes) {
    const auto dir = imuwb::test::scratch_dir("column_cache");
    const fs::path src = dir / "s.txt";
    put_bytes(src, std::string(200000, 'a'));
    const auto k1 = cache_key_of(src, "o");
    ASSERT_TRUE(k1);
    EXPECT_EQ(k1->size, 200000u);
    EXPECT_EQ(k1->options, "o");
    // The same bytes rewritten in place with the old time restored: the ends still tell.
    std::string b(200000, 'a');
    b[199990] = 'b';
    put_bytes(src, b);
    struct timespec ts[2] = {{0, UTIME_OMIT},
                             {k1->mtime_ns / 1000000000, k1->mtime_ns % 1000000000}};
    ASSERT_EQ(::utimensat(AT_FDCWD, src.c_str(), ts, 0), 0);
    const auto k2 = cache_key_of(src, "o");
    ASSERT_TRUE(k2);
    EXPECT_EQ(k2->mtime_ns, k1->mtime_ns);
    EXPECT_NE(k2->ends_hash, k1->ends_hash);
    std::string why;
    EXPECT_FALSE(cache_key_of(dir / "missing", "o", &why));
    EXPECT_NE(why.find("missing"), std::string::npos);
    EXPECT_FALSE(cache_key_of(dir, "o", &why));  // a folder
}

// open_session over real recordings by other people: the second open reads the cache and gives
// the session the first decoded.
class CachedOpen : public ::testing::TestWithParam<const char*> {};

TEST_P(CachedOpen, SecondOpenReadsTheCacheAndGivesTheSameSession) {
    IMUWB_REQUIRE_SHARED(shared, GetParam());
    const auto dir = imuwb::test::scratch_dir("cached_open");
    const fs::path p = dir / shared.filename();
    fs::copy_file(shared, p);
    OpenOptions o;
    o.column_cache_min_bytes = 0;
    o.rate_hz = 40.0;  // raw logs without times
    const auto a = open_session(p, o);
    ASSERT_TRUE(a.ok()) << a.message;
    const fs::path cache = imuwb::io::column_cache_path(p);
    EXPECT_EQ(cache, fs::path(p.string() + ".imuwbcache"));
    EXPECT_EQ(a.session.report.column_cache, "written to " + cache.string());
    ASSERT_TRUE(fs::exists(cache));
    const auto b = open_session(p, o);
    ASSERT_TRUE(b.ok()) << b.message;
    EXPECT_EQ(b.session.report.column_cache, "read from " + cache.string());
    expect_same_session(a.session, b.session);
    // Decoded once more without the cache: the same again.
    OpenOptions off = o;
    off.column_cache = false;
    const auto c = open_session(p, off);
    ASSERT_TRUE(c.ok()) << c.message;
    EXPECT_EQ(c.session.report.column_cache, "");
    expect_same_session(c.session, b.session);
}

INSTANTIATE_TEST_SUITE_P(
    Shared, CachedOpen,
    ::testing::Values("serial-captures/both-streams.bin", "raw-logs/calibration_circle.txt",
                      "ros1-bag-raw-string/imu.bag", "ros2-mcap/11sec_motion_0.mcap",
                      "ros2-sqlite/Adrian_stationary_0.db3", "matlab/stationary_imu_data.mat"));

TEST(CachedOpenRules, AChangedSourceADifferentRateOrADamagedCacheIsDecodedAgain) {
    IMUWB_REQUIRE_SHARED(shared, "raw-logs/calibration_circle.txt");
    const auto dir = imuwb::test::scratch_dir("cached_open");
    const fs::path p = dir / "log.txt";
    fs::copy_file(shared, p);
    OpenOptions o;
    o.column_cache_min_bytes = 0;
    o.rate_hz = 40.0;
    const auto a = open_session(p, o);
    ASSERT_TRUE(a.ok()) << a.message;
    const std::string cache = imuwb::io::column_cache_path(p).string();
    // Another rate: another session, not the cached one.
    OpenOptions o2 = o;
    o2.rate_hz = 20.0;
    const auto b = open_session(p, o2);
    ASSERT_TRUE(b.ok()) << b.message;
    EXPECT_EQ(b.session.report.column_cache.rfind("written to " + cache, 0), 0u)
        << b.session.report.column_cache;
    EXPECT_NE(b.session.report.column_cache.find("stale"), std::string::npos);
    EXPECT_NE(b.session.rate_hz, a.session.rate_hz);
    // The source grows by one line: decoded again, with the new sample.
    {
        std::ofstream(p, std::ios::app)
            << "$VNYMR,+010.000,+000.000,+000.000,+0.1000,+0.2000,+0.3000,-00.000,+00.000,"
               "-09.810,+0.001000,-0.002000,+0.000300*00\n";
    }
    const auto c = open_session(p, o2);
    ASSERT_TRUE(c.ok()) << c.message;
    EXPECT_EQ(c.session.report.column_cache.rfind("written to", 0), 0u)
        << c.session.report.column_cache;
    EXPECT_EQ(c.session.report.lines_total, b.session.report.lines_total + 1);
    // A damaged cache: decoded again and the cache written anew; the note says what was wrong.
    put_bytes(cache, "not a cache at all, but long enough to hold a prefix");
    const auto d = open_session(p, o2);
    ASSERT_TRUE(d.ok()) << d.message;
    EXPECT_NE(d.session.report.column_cache.find("byte 0"), std::string::npos)
        << d.session.report.column_cache;
    expect_same_session(c.session, d.session);
    EXPECT_EQ(open_session(p, o2).session.report.column_cache, "read from " + cache);
}

TEST(CachedOpenRules, NamesTheFileAsNowSpelled) {
    IMUWB_REQUIRE_SHARED(shared, "serial-captures/both-streams.bin");
    const auto dir = imuwb::test::scratch_dir("cached_open");
    fs::create_directories(dir / "sub");
    const fs::path p = dir / "sub" / "cap.bin";
    fs::copy_file(shared, p);
    OpenOptions o;
    o.column_cache_min_bytes = 0;
    const auto a = open_session(p, o);
    ASSERT_TRUE(a.ok()) << a.message;
    ASSERT_FALSE(a.session.report.warnings.empty());
    const fs::path other = dir / "sub" / "." / "cap.bin";
    const auto b = open_session(other, o);
    ASSERT_TRUE(b.ok()) << b.message;
    EXPECT_EQ(b.session.report.column_cache.rfind("read from", 0), 0u);
    EXPECT_EQ(b.session.source_path, other.string());
    bool named = false;
    for (const auto& w : b.session.report.warnings) {
        EXPECT_EQ(w.find(p.string() + ":"), std::string::npos) << w;
        named = named || w.rfind(other.string() + ":", 0) == 0;
    }
    const auto c = open_session(other, [&] {
        OpenOptions n = o;
        n.column_cache = false;
        return n;
    }());
    EXPECT_EQ(b.session.report.warnings, c.session.report.warnings);
    EXPECT_TRUE(named) << "no warning names the file";
}

TEST(CachedOpenRules, SmallFilesAndTheSwitchAreNotCachedCsvIsByItsOptions) {
    IMUWB_REQUIRE_SHARED(shared, "raw-logs/calibration_circle.txt");
    IMUWB_REQUIRE_SHARED(csv, "csv-export/stationary_data_5min_0.csv");
    const auto dir = imuwb::test::scratch_dir("cached_open");
    fs::copy_file(shared, dir / "log.txt");
    fs::copy_file(csv, dir / "d.csv");
    OpenOptions o;
    o.rate_hz = 40.0;  // the default threshold: 128 MiB, far above these files
    EXPECT_EQ(open_session(dir / "log.txt", o).session.report.column_cache, "");
    o.column_cache_min_bytes = 0;
    // A CSV's import options are part of the key: other options, another session.
    const std::string csv_cache = (dir / "d.csv").string() + ".imuwbcache";
    const auto c = open_session(dir / "d.csv", o);
    ASSERT_TRUE(c.ok()) << c.message;
    EXPECT_EQ(c.session.report.column_cache, "written to " + csv_cache);
    const auto c2 = open_session(dir / "d.csv", o);
    EXPECT_EQ(c2.session.report.column_cache, "read from " + csv_cache);
    expect_same_session(c.session, c2.session);
    OpenOptions no_time = o;
    no_time.csv.time_column = "-";  // samples at the given rate instead of the file's times
    const auto c3 = open_session(dir / "d.csv", no_time);
    ASSERT_TRUE(c3.ok()) << c3.message;
    EXPECT_EQ(c3.session.report.column_cache.rfind("written to " + csv_cache, 0), 0u)
        << c3.session.report.column_cache;
    EXPECT_NE(c3.session.report.clock, c.session.report.clock);
    fs::remove(csv_cache);
    ::setenv("IMUWB_COLUMN_CACHE", "off", 1);
    EXPECT_EQ(open_session(dir / "log.txt", o).session.report.column_cache, "");
    ::unsetenv("IMUWB_COLUMN_CACHE");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
    // IMUWB_COLUMN_CACHE_DIR puts every cache in one folder, named after the source's path.
    const fs::path elsewhere = dir / "caches";
    fs::create_directories(elsewhere);
    ::setenv("IMUWB_COLUMN_CACHE_DIR", elsewhere.c_str(), 1);
    const auto e = open_session(dir / "log.txt", o);
    const fs::path where = imuwb::io::column_cache_path(dir / "log.txt");
    ::unsetenv("IMUWB_COLUMN_CACHE_DIR");
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_EQ(where.parent_path(), elsewhere);
    EXPECT_TRUE(where.filename().string().ends_with("-log.txt.imuwbcache")) << where;
    EXPECT_EQ(e.session.report.column_cache, "written to " + where.string());
    EXPECT_TRUE(fs::exists(where));
}

// The workstation's deferred write (OpenOptions::deferred_cache_write, io::CacheWrite): the
// open leaves the job, which writes the cache later, or stops and leaves nothing when cancelled.
TEST(CachedOpenRules, ADeferredWriteIsLeftToTheCallerAndStopsWhenCancelled) {
    IMUWB_REQUIRE_SHARED(shared, "ros1-bag-raw-string/imu.bag");
    const auto dir = imuwb::test::scratch_dir("cached_open");
    const fs::path p = dir / "imu.bag";
    fs::copy_file(shared, p);
    const fs::path cache = imuwb::io::column_cache_path(p);
    OpenOptions o;
    o.column_cache_min_bytes = 0;
    std::optional<imuwb::io::CacheWrite> job;
    o.deferred_cache_write = &job;
    const auto a = open_session(p, o);
    ASSERT_TRUE(a.ok()) << a.message;
    ASSERT_TRUE(job);
    EXPECT_EQ(a.session.report.column_cache, "to be written to " + cache.string());
    EXPECT_FALSE(fs::exists(cache));  // nothing written yet
    const std::atomic<bool> cancelled{true};
    const std::string stopped = job->run(a.session, &cancelled);
    EXPECT_NE(stopped.find("cancelled"), std::string::npos) << stopped;
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
    EXPECT_EQ(job->run(a.session), "written to " + cache.string());
    job.reset();
    const auto b = open_session(p, o);
    EXPECT_EQ(b.session.report.column_cache, "read from " + cache.string());
    EXPECT_FALSE(job);  // a cache that was read leaves nothing to write
    expect_same_session(a.session, b.session);
}
