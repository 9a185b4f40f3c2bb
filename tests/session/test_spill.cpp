// Spilled columns (column.hpp, builder.hpp spill_above): a session too large for memory is
// written to unnamed files as it is built and read back through mappings; what the session
// holds must be what the builder would have held in memory, NaN for NaN.
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "column_compare.hpp"
#include "imuwb/session/builder.hpp"
#include "imuwb/session/column.hpp"
#include "test_data.hpp"

using namespace imuwb::session;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using imuwb::test::same_samples;

// A part of a file as the session reader decodes it: rows [first, first + n) with gyro in
// every row, accel only in rows past `accel_from`, temperature only before `temp_to`.
SessionBuilder part(std::size_t first, std::size_t n, std::size_t accel_from, std::size_t temp_to) {
    SessionBuilder b;
    b.store_samples_as(Column::Storage::F32);
    for (std::size_t i = first; i < first + n; ++i) {
        imuwb::protocol::Sample s;
        s.fields |= imuwb::protocol::field::Gyro;
        s.gyro = {1e-3 * std::sin(0.01 * static_cast<double>(i)), -2e-3, static_cast<double>(i)};
        if (i >= accel_from) {
            s.fields |= imuwb::protocol::field::Accel;
            s.accel = {0.01, -0.02, -9.8 + 1e-4 * static_cast<double>(i % 97)};
        }
        if (i < temp_to) {
            s.fields |= imuwb::protocol::field::Temperature;
            s.temperature_C = 25.0 + 1e-3 * static_cast<double>(i);
        }
        s.fields |= imuwb::protocol::field::Count;
        s.count = static_cast<std::uint64_t>(i);
        b.add(0.005 * static_cast<double>(i), s);
    }
    return b;
}

Session build(std::size_t spill_bytes, std::size_t* spilled = nullptr) {
    constexpr std::size_t kRows = 200000, kPart = 25000;
    SessionBuilder merged;
    if (spill_bytes) merged.spill_above(spill_bytes, imuwb::test::scratch_dir("session_spill"));
    for (std::size_t first = 0; first < kRows; first += kPart)
        merged.append(part(first, kPart, 60000, 130000));
    if (spilled) *spilled = merged.spilled_rows();
    return merged.finish();
}

}  // namespace

TEST(ColumnMapped, ReadsTheFileAndCopiesItBackBeforeAnyChange) {
    const std::vector<float> v = {0.5f, -1.25f, 3.0e-5f, std::numeric_limits<float>::quiet_NaN()};
    const auto dir = imuwb::test::scratch_dir("column_mapped");
    std::string name = (dir / "column-XXXXXX").string();
    const int fd = ::mkstemp(name.data());
    ASSERT_GE(fd, 0) << dir;
    ::unlink(name.c_str());  // the descriptor and then the mapping keep it
    ASSERT_EQ(::write(fd, v.data(), v.size() * sizeof(float)),
              static_cast<ssize_t>(v.size() * sizeof(float)));
    void* p = ::mmap(nullptr, v.size() * sizeof(float), PROT_READ, MAP_SHARED, fd, 0);
    ::close(fd);  // the mapping keeps the file
    ASSERT_NE(p, MAP_FAILED);
    auto map = std::make_shared<const ColumnMapping>(p, v.size() * sizeof(float));
    Column c = Column::mapped(map, Column::Storage::F32, v.size());
    ASSERT_TRUE(c.is_mapped());
    ASSERT_EQ(c.size(), v.size());
    EXPECT_EQ(c[1], -1.25);
    EXPECT_EQ(c.f32().data(), static_cast<const float*>(p)) << "read where it lies, no copy";
    EXPECT_EQ(c.samples().size(), v.size());
    c.drop_resident();  // the pages come back from the file
    EXPECT_EQ(c[2], static_cast<double>(3.0e-5f));
    const Column copy = c;  // shares the mapping
    c.set(0, 7.0);          // a change: the samples are copied into memory first
    EXPECT_FALSE(c.is_mapped());
    EXPECT_EQ(c[0], 7.0);
    EXPECT_EQ(c[1], -1.25);
    EXPECT_TRUE(std::isnan(c[3]));
    EXPECT_TRUE(copy.is_mapped());
    EXPECT_EQ(copy[0], 0.5) << "the other column still reads the file";
    c.push_back(1.0);
    EXPECT_EQ(c.size(), v.size() + 1);
}

TEST(SessionSpill, ASpilledSessionHoldsWhatTheBuilderWouldHaveHeldInMemory) {
    const Session plain = build(0);
    std::size_t spilled = 0;
    // 1 MiB: the first append spills, and every 64 MiB after (all of it at finish).
    const Session spill = build(std::size_t{1} << 20, &spilled);
    EXPECT_GT(spilled, 0u);
    ASSERT_EQ(spill.time_s, plain.time_s);
    EXPECT_EQ(spill.rate_hz, plain.rate_hz);
    EXPECT_EQ(spill.report.gaps, plain.report.gaps);
    ASSERT_EQ(spill.channels.size(), plain.channels.size());
    for (std::size_t c = 0; c < plain.channels.size(); ++c) {
        const auto& a = plain.channels[c];
        const auto& b = spill.channels[c];
        EXPECT_EQ(a.name, b.name);
        EXPECT_EQ(a.unit, b.unit);
        EXPECT_FALSE(a.values.is_mapped()) << a.name;
        EXPECT_TRUE(b.values.is_mapped()) << b.name;
        EXPECT_TRUE(same_samples(a.values, b.values)) << a.name;
        b.values.drop_resident();
        EXPECT_TRUE(same_samples(a.values, b.values)) << a.name << " after its pages were dropped";
    }
    // A channel that starts after the first spill reads NaN before it; one that stops, after.
    const auto* accel = spill.find("accel_z");
    const auto* temp = spill.find("temperature");
    ASSERT_TRUE(accel && temp);
    EXPECT_TRUE(std::isnan(accel->values[59999]));
    EXPECT_FALSE(std::isnan(accel->values[60000]));
    EXPECT_FALSE(std::isnan(temp->values[129999]));
    EXPECT_TRUE(std::isnan(temp->values[130000]));
}

TEST(SessionSpill, AnUnwritableFolderIsAnErrorNamingIt) {
    SessionBuilder merged;
    merged.spill_above(1, "/nonexistent/imuwb-spill");
    try {
        merged.append(part(0, 1000, 0, 0));
        (void)merged.finish();
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/imuwb-spill"), std::string::npos)
            << e.what();
    }
}
