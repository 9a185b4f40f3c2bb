// Column (session/column.hpp): float32 or double storage, read as double; the builder's choice.
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "imuwb/session/builder.hpp"
#include "imuwb/session/column.hpp"

using imuwb::protocol::Sample;
using namespace imuwb::session;
namespace field = imuwb::protocol::field;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The float nearest to v, as double (what a float column reads back).
double f32(double v) {
    return static_cast<double>(static_cast<float>(v));
}
}  // namespace

TEST(Column, DoubleStorageKeepsEveryDigit) {
    Column c = std::vector<double>{0.1, -9.80665, 4.4e-5};
    EXPECT_FALSE(c.is_f32());
    EXPECT_EQ(c[0], 0.1);
    EXPECT_EQ(c[1], -9.80665);
    EXPECT_EQ(c.bytes(), 3 * sizeof(double));
    EXPECT_EQ(c.f64().size(), 3u);
    EXPECT_TRUE(c.f32().empty());
}

TEST(Column, FloatStorageReadsTheNearestFloatAndHalvesTheBytes) {
    Column c(Column::Storage::F32);
    c.push_back(0.1);
    c.push_back(-9.80665);
    c.push_back(kNaN);
    ASSERT_TRUE(c.is_f32());
    EXPECT_EQ(c.size(), 3u);
    EXPECT_EQ(c.bytes(), 3 * sizeof(float));
    EXPECT_EQ(c[0], f32(0.1));
    EXPECT_NE(c[0], 0.1);  // the storage is really float
    // A VectorNav field's 7 significant digits survive: within half a float ulp (6e-8 relative).
    EXPECT_LE(std::fabs(c[1] / -9.80665 - 1.0), 6e-8);
    EXPECT_TRUE(std::isnan(c[2]));
    c.set(2, 1.5);
    EXPECT_EQ(c.back(), 1.5);
}

TEST(Column, ConvertingStorageAndAppendingAcrossStorages) {
    Column d = std::vector<double>{0.1, 0.2};
    Column f(Column::Storage::F32);
    f.push_back(0.3);
    d.append(f);  // a float converts to double exactly
    EXPECT_EQ(d.size(), 3u);
    EXPECT_EQ(d[2], f32(0.3));
    f.append(Column(std::vector<double>{0.4}));
    EXPECT_EQ(f[1], f32(0.4));
    d.set_storage(Column::Storage::F32);
    EXPECT_TRUE(d.is_f32());
    EXPECT_EQ(d[0], f32(0.1));
    d.set_storage(Column::Storage::F64);
    EXPECT_EQ(d[0], f32(0.1));  // back to double: the float's value, exactly
}

TEST(Column, ResizeAssignTransformAndIterators) {
    Column c(Column::Storage::F32);
    c.assign(4, 2.0);
    c.resize(6);  // NaN fill
    EXPECT_TRUE(std::isnan(c[5]));
    c.transform([](double v) { return std::isnan(v) ? 0.0 : v * 0.5; });
    EXPECT_EQ(c[0], 1.0);
    EXPECT_EQ(c[5], 0.0);
    const double sum = std::accumulate(c.begin(), c.end(), 0.0);
    EXPECT_EQ(sum, 4.0);
    EXPECT_EQ(c.end() - c.begin(), 6);
    EXPECT_EQ(*(c.begin() + 3), 1.0);
    EXPECT_EQ(c.to_vector(), (std::vector<double>{1, 1, 1, 1, 0, 0}));
}

TEST(Column, EqualityComparesValuesWhateverTheStorage) {
    Column f(Column::Storage::F32);
    f.push_back(0.5);
    f.push_back(0.25);
    EXPECT_TRUE(f == Column(std::vector<double>{0.5, 0.25}));
    EXPECT_TRUE(f == (std::vector<double>{0.5, 0.25}));
    EXPECT_FALSE(f == (std::vector<double>{0.5}));
    EXPECT_FALSE(Column(std::vector<double>{kNaN}) == Column(std::vector<double>{kNaN}));
}

TEST(DoubleView, UsesTheColumnsMemoryWhenDoubleAndCopiesTheRangeWhenFloat) {
    Column d = std::vector<double>{1, 2, 3, 4};
    const DoubleView vd(d, 1, 2);
    EXPECT_EQ(vd.span().data(), d.f64().data() + 1);  // no copy
    EXPECT_EQ(vd.size(), 2u);
    Column f(Column::Storage::F32);
    for (double v : {1.0, 2.0, 3.0, 4.0})
        f.push_back(v);
    const DoubleView vf(f, 2);
    ASSERT_EQ(vf.size(), 2u);
    EXPECT_EQ(vf[0], 3.0);
    EXPECT_EQ(vf[1], 4.0);
    const DoubleView past(f, 10, 3);  // clamped, never out of range
    EXPECT_EQ(past.size(), 0u);
}

TEST(Column, SamplesViewReadsEitherStorage) {
    Column f(Column::Storage::F32);
    f.push_back(0.1);
    f.push_back(0.2);
    const imuwb::Samples s = f.samples();
    EXPECT_TRUE(s.is_f32());
    EXPECT_EQ(s[1], f32(0.2));
    EXPECT_EQ(s.subspan(1, 5).size(), 1u);
}

TEST(SessionBuilder, FloatSamplesWhenAskedWithCountersExact) {
    SessionBuilder b;
    b.store_samples_as(Column::Storage::F32);
    Sample s;
    s.fields = field::Gyro | field::Count;
    s.gyro = {0.1, 0.2, 0.3};
    for (std::uint64_t k = 0; k < 3; ++k) {
        s.count = 4'000'000'001ULL + k;  // does not fit a float's 24-bit mantissa
        b.add(static_cast<double>(k) * 0.005, s);
    }
    const Session out = b.finish();
    const Channel* gx = out.find("gyro_x");
    const Channel* cnt = out.find("count");
    ASSERT_TRUE(gx && cnt);
    EXPECT_TRUE(gx->values.is_f32());
    EXPECT_EQ(gx->values[0], f32(0.1));
    EXPECT_FALSE(cnt->values.is_f32());
    EXPECT_EQ(cnt->values[2], 4'000'000'003.0);
    EXPECT_EQ(out.report.gaps, 0u);  // the counter steps by one: no gap from rounding

    SessionBuilder plain;  // the default: double (ROS messages carry float64)
    plain.add(0.0, s);
    const Session d = plain.finish();
    const Channel* dx = d.find("gyro_x");
    ASSERT_TRUE(dx);
    EXPECT_FALSE(dx->values.is_f32());
}

// A quaternion computed from yaw/pitch/roll (ASCII YMR) is no column; one the unit sent is.
TEST(SessionBuilder, DerivedQuaternionIsNotAColumnButASentOneIs) {
    Sample s;
    s.fields = field::Ypr | field::Quaternion | field::QuaternionDerived;
    s.ypr_rad = {0.1, 0.2, 0.3};
    SessionBuilder b;
    b.add(0.0, s);
    const Session derived = b.finish();
    EXPECT_EQ(derived.find("quat_w"), nullptr);
    EXPECT_NE(derived.find("yaw"), nullptr);
    s.fields = field::Quaternion;  // binary: the unit's own quaternion
    b.add(0.0, s);
    const Session sent = b.finish();
    EXPECT_NE(sent.find("quat_w"), nullptr);
    EXPECT_NE(sent.find("yaw"), nullptr);  // the angles from it, as before
}
