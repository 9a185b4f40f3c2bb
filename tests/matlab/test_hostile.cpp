// Hostile .mat files: headers that declare far more data than the file holds must give a clear
// error before anyone allocates for them.
#include <sys/resource.h>

#include <gtest/gtest.h>

#include "imuwb/matlab/mat_file.hpp"
#include "test_data.hpp"

namespace {

long peak_rss_kb() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss;
}

}  // namespace

// Found by fuzz_matlab_read: a 548-byte compressed v5 file whose struct field `log.gyro`
// declares 2^30 doubles. matio allocated 8 GiB for it lazily and the reader then copied it:
// 16 GiB resident and three minutes before the fix.
TEST(MatHostile, StructFieldDimsLargerThanTheFileAreRefusedBeforeAllocating) {
    const auto file = imuwb::test::source_dir() /
                      "tests/fuzz/corpus/matlab_read/regression-struct-field-dims-8gib.mat";
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    const long before = peak_rss_kb();
    imuwb::matlab::ReadOptions o;
    o.rate_hz = 40.0;
    try {
        (void)imuwb::matlab::read_mat(file, o);
        FAIL() << "a hostile file was accepted";
    } catch (const imuwb::matlab::MatError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(file.string()), std::string::npos) << what;
        EXPECT_NE(what.find("variable log"), std::string::npos) << what;
        EXPECT_NE(what.find("too large for this file"), std::string::npos) << what;
    }
    EXPECT_LT(peak_rss_kb() - before, 256 * 1024) << "the reader allocated for the header";
}
