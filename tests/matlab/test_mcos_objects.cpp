// MATLAB table and timetable objects (MCOS): files saved by MATLAB itself, from three other
// projects' repositories (tests/data/matlab-objects/README.md), checked against the generator
// scripts' values; a table written here to the documented layout; and what is not a table.
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "imuwb/matlab/mat_file.hpp"
#include "mcos_builder.hpp"
#include "test_data.hpp"

namespace {

using namespace imuwb;
namespace mm = imuwb::matlab;

// Values MATLAB wrote as doubles from decimal literals: read back exactly.
constexpr double kExact = 0.0;
// datetime / duration: milliseconds in a double, divided by 1000 and made relative.
constexpr double kTimeTol = 1e-9;

std::filesystem::path data(const std::string& f) {
    return imuwb::test::source_dir() / "tests/data/matlab-objects" / f;
}

mm::ReadResult read(const std::filesystem::path& p, const std::string& var, double rate = 0) {
    mm::ReadOptions o;
    o.variable = var;
    o.rate_hz = rate;
    return mm::read_mat(p, o);
}

std::vector<double> channel(const mm::ReadResult& r, const std::string& name) {
    static const std::vector<double> none;
    if (const auto* c = r.session.find(name)) return c->values.to_vector();
    ADD_FAILURE() << "no channel " << name;
    return none;
}

void expect_values(const std::vector<double>& got, const std::vector<double>& want,
                   double tol = kExact) {
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
        if (std::isnan(want[i]))
            EXPECT_TRUE(std::isnan(got[i])) << i;
        else
            EXPECT_NEAR(got[i], want[i], tol) << i;
    }
}

double origin(const mm::ReadResult& r) {
    return r.session.metadata.value("time_origin_s", NAN);
}

class GeneratorTables : public ::testing::TestWithParam<std::string> {};

TEST_P(GeneratorTables, TablesHoldTheGeneratorsValues) {
    const auto file = data(GetParam());
    // test_tables_gen.m line 3: table([1.1; 2.2; 3.3], [4.4; 5.5; 6.6]).
    auto r = read(file, "table_numeric", 1.0);
    EXPECT_EQ(r.layout_kind, "table");
    expect_values(channel(r, "Var1"), {1.1, 2.2, 3.3});
    expect_values(channel(r, "Var2"), {4.4, 5.5, 6.6});
    EXPECT_EQ(r.session.metadata["matlab"]["object"]["rows"], 3);
    // Line 21: named variables.
    r = read(file, "table_var_names", 1.0);
    expect_values(channel(r, "X"), {10, 20, 30});
    expect_values(channel(r, "Y"), {100, 200, 300});
    // Line 19: a NaN kept; the string column left out, and said.
    r = read(file, "table_nan", 1.0);
    expect_values(channel(r, "Var1"), {1.1, NAN, 3.3});
    bool said = false;
    for (const auto& w : r.session.report.warnings)
        said = said || w.find("Var2") != std::string::npos;
    EXPECT_TRUE(said);
    // Lines 7-9: a datetime column is the time (2020-01-01 + days(0:2)), a duration a channel.
    r = read(file, "table_time");
    expect_values(r.session.time_s, {0, 86400, 172800}, kTimeTol);
    EXPECT_NEAR(origin(r), 1577836800.0, kTimeTol);
    expect_values(channel(r, "Duration"), {30, 60, 90}, kTimeTol);
    // Lines 35-37: a 3x2 variable, time from a datetime (2023-01-01 + days).
    r = read(file, "table_multi_col_data");
    expect_values(channel(r, "multicoldata_1"), {1, 2, 3});
    expect_values(channel(r, "multicoldata_2"), {4, 5, 6});
    EXPECT_NEAR(origin(r), 1672531200.0, kTimeTol);
}

TEST_P(GeneratorTables, TimetablesTakeTheirRowTimes) {
    const auto file = data(GetParam());
    struct Case {
        const char* var;
        double origin_s;               // absolute time of the first row
        std::vector<double> relative;  // times from it
    };
    // test_tables_gen.m lines 56-77.
    const Case cases[] = {
        {"timetable_datetime", 1672531200.0, {0, 86400, 172800}},
        {"timetable_duration", 10.0, {0, 10, 20}},
        {"timetable_from_sample_rate", 0.0, {0, 1e-4, 2e-4}},
        {"timetable_from_duration", 0.0, {0, 1, 2}},
        {"timetable_from_starttime_duration", 10.0, {0, 1, 2}},
        {"timetable_from_starttime_datetime", 1577836800.0, {0, 1, 2}},
        {"timetable_with_attrs", 1672531200.0, {0, 86400, 172800}},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.var);
        const auto r = read(file, c.var);
        EXPECT_EQ(r.layout_kind, "timetable");
        expect_values(channel(r, "data1"), {1, 2, 3});
        expect_values(r.session.time_s, c.relative, kTimeTol);
        EXPECT_NEAR(origin(r), c.origin_s, kTimeTol);
    }
    // Line 64: two columns of data2 on duration row times.
    auto r = read(file, "timetable_multi_col");
    expect_values(channel(r, "data2_1"), {1, 2, 3});
    expect_values(channel(r, "data2_2"), {4, 5, 6});
    // Line 66: the variable named Pressure is the pressure channel.
    r = read(file, "timetable_var_names");
    EXPECT_NE(r.session.find("pressure"), nullptr);
    // Line 79-86: VariableUnits are kept in the metadata.
    r = read(file, "timetable_with_attrs");
    EXPECT_EQ(r.session.metadata["matlab"]["object"]["variable_units"]["data1"], "m/s");
    // Line 77: a calendar step (calmonths) has no fixed length: said, and a rate is needed.
    r = read(file, "timetable_from_starttime_calendarDuration", 1.0);
    bool said = false;
    for (const auto& w : r.session.report.warnings)
        said = said || w.find("RowTimes could not be read") != std::string::npos;
    EXPECT_TRUE(said);
}

TEST_P(GeneratorTables, WithoutAVariableNameTheFirstTableWithNumbersIsRead) {
    const auto r = read(data(GetParam()), "", 1.0);
    EXPECT_TRUE(r.layout_kind == "table" || r.layout_kind == "timetable") << r.layout_kind;
    // Never the subsystem's bytes as data (the issue: one channel "col1" of the workspace).
    for (const auto& c : r.session.channels)
        EXPECT_LE(c.values.size(), 3u) << c.name;
}

TEST_P(GeneratorTables, OtherObjectsAreNamedNotRead) {
    try {
        (void)read(data(GetParam()), "cat_scalar", 1.0);
        ADD_FAILURE() << "a categorical was read";
    } catch (const mm::MatError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("categorical"), std::string::npos) << m;
        EXPECT_NE(m.find("table2struct"), std::string::npos) << m;
    }
}

INSTANTIATE_TEST_SUITE_P(V7AndV73, GeneratorTables,
                         ::testing::Values("matio_test_tables_v7.mat",
                                           "matio_test_tables_v73.mat"));

TEST(MatlabObjects, OlderMatlabsTablesAreRead) {
    // FileWrapper__ 3 (2018): MatFileHandler's table_, variable2 = [1 2; 3 4; 5 6].
    auto r = read(data("mfh_table.mat"), "", 1.0);
    EXPECT_EQ(r.variable, "table_");
    expect_values(channel(r, "variable2_1"), {1, 3, 5});
    expect_values(channel(r, "variable2_2"), {2, 4, 6});
    // FileWrapper__ 2 (2018): MFL's t, x = [10; 20].
    r = read(data("mfl_table.mat"), "", 1.0);
    expect_values(channel(r, "x"), {10, 20});
    // FileWrapper__ 4 (2025): a cell of numbers is a column.
    r = read(data("mfh_table-with-strings.mat"), "", 1.0);
    expect_values(channel(r, "Numbers"), {1, 2, 3, 4, 5});
    // timetable_gen.m tt3: two variables on datetime rows.
    r = read(data("matio_old_test_timetable_v7.mat"), "tt3");
    expect_values(channel(r, "data1"), {1, 2, 3});
    expect_values(channel(r, "data3"), {7, 8, 9});
    expect_values(r.session.time_s, {0, 86400, 172800}, kTimeTol);
}

TEST(MatlabObjects, AFileOfDatetimesOnlyIsAClearError) {
    try {
        (void)mm::read_mat(data("matio_test_time_v7.mat"));
        ADD_FAILURE() << "read";
    } catch (const mm::MatError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("dt_basic (datetime)"), std::string::npos) << m;
        EXPECT_NE(m.find("only table and timetable"), std::string::npos) << m;
    }
}

TEST(MatlabObjects, AnImuTableWrittenToTheLayoutIsASession) {
    // What a student's fiveMinImu.mat holds: a table of t, gyro (N x 3), accel (N x 3).
    matlab::test::TableSpec t;
    t.rows = 500;
    t.names = {"t", "gyro", "accel"};
    t.widths = {1, 3, 3};
    t.columns.resize(3);
    for (std::uint32_t i = 0; i < t.rows; ++i)
        t.columns[0].push_back(0.01 * i);
    for (int k = 0; k < 3; ++k)
        for (std::uint32_t i = 0; i < t.rows; ++i) {
            t.columns[1].push_back(k == 0 ? 0.001 * i : 0.01 * (k + 1));
            t.columns[2].push_back(k == 2 ? -9.81 : 0.1 * (k + 1));
        }
    const auto dir = imuwb::test::scratch_dir("mcos_imu_table");
    for (bool compress : {false, true}) {
        SCOPED_TRACE(compress ? "compressed" : "plain");
        const auto p = dir / (compress ? "z.mat" : "plain.mat");
        const auto bytes = matlab::test::table_file("fiveMinImu", t, compress);
        std::ofstream(p, std::ios::binary)
            .write(reinterpret_cast<const char*>(bytes.data()),
                   static_cast<std::streamsize>(bytes.size()));
        const auto r = mm::read_mat(p);
        EXPECT_EQ(r.variable, "fiveMinImu");
        EXPECT_EQ(r.layout_kind, "table");
        ASSERT_EQ(r.session.time_s.size(), 500u);
        EXPECT_NEAR(r.session.rate_hz, 100.0, 1e-6);
        const auto& gx = channel(r, "gyro_x");
        ASSERT_EQ(gx.size(), 500u);
        EXPECT_DOUBLE_EQ(gx[123], 0.123);
        EXPECT_DOUBLE_EQ(channel(r, "gyro_z")[7], 0.03);
        EXPECT_DOUBLE_EQ(channel(r, "accel_z")[499], -9.81);
        EXPECT_EQ(r.session.find("col1"), nullptr);
    }
    // Cut anywhere: an error naming the file, never a crash or bytes as data.
    const auto full = matlab::test::table_file("fiveMinImu", t, true);
    for (std::size_t cut : {std::size_t{130}, full.size() / 3, full.size() / 2, full.size() - 9}) {
        const auto p = dir / ("cut" + std::to_string(cut) + ".mat");
        std::ofstream(p, std::ios::binary)
            .write(reinterpret_cast<const char*>(full.data()), static_cast<std::streamsize>(cut));
        try {
            const auto r = mm::read_mat(p);
            ADD_FAILURE() << "cut " << cut << " read as " << r.layout_kind;
        } catch (const mm::MatError& e) {
            EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
        }
    }
}

}  // namespace
