// Hostile .mat files: headers that declare far more data than the file holds must give a clear
// error before the declared data is copied or touched.
#include <sys/resource.h>

#include <gtest/gtest.h>

#include "imuwb/matlab/mat_file.hpp"
#include "sanitizers.hpp"
#include "test_data.hpp"

namespace {

long peak_rss_kb() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss;
}

std::filesystem::path seed(const std::string& name) {
    return imuwb::test::source_dir() / "tests/fuzz/corpus/matlab_read" / name;
}

// The error read_mat gives for `file` (read at 40 Hz when it has no time); a test failure and an
// empty string when it accepts the file.
std::string refusal(const std::filesystem::path& file) {
    imuwb::matlab::ReadOptions o;
    o.rate_hz = 40.0;
    try {
        (void)imuwb::matlab::read_mat(file, o);
    } catch (const imuwb::matlab::MatError& e) {
        return e.what();
    }
    ADD_FAILURE() << "a hostile file was accepted: " << file;
    return {};
}

}  // namespace

// Found by fuzz_matlab_read: a 548-byte compressed v5 file whose struct field `log.gyro`
// declares 2^30 doubles. matio allocated 8 GiB for it lazily and the reader then copied it:
// 16 GiB resident and three minutes before the fix. matio still reserves the 8 GiB (its data
// pass is the first to see the field; the pages stay untouched), and the reader refuses the
// variable before reading or copying any of it.
TEST(MatHostile, StructFieldDimsLargerThanTheFileAreRefusedBeforeTheDataIsCopied) {
    const auto file = seed("regression-struct-field-dims-8gib.mat");
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    const long before = peak_rss_kb();
    const std::string what = refusal(file);
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find("variable log"), std::string::npos) << what;
    EXPECT_NE(what.find("too large for this file"), std::string::npos) << what;
#if defined(IMUWB_UNDER_ASAN)
    // Under AddressSanitizer the shadow of matio's untouched 8 GiB reservation is written
    // (1 GiB resident), so resident memory says nothing here; the release build checks it.
    (void)before;
#else
    EXPECT_LT(peak_rss_kb() - before, 256 * 1024) << "the declared data was touched or copied";
#endif
}

// Found by fuzz_matlab_read: 548-byte compressed v5 files whose struct headers declare millions
// of fields or elements (19 million field names here). matio allocates one matvar_t for each
// while it lists the variables, before any data is read: 2.4 GB resident for 548 bytes. The
// header scan counts what a variable declares first and refuses it, naming the byte offset.
TEST(MatHostile, StructsDeclaringMillionsOfArraysAreRefusedBeforeMatioListsThem) {
    const auto file = seed("regression-struct-19m-fieldnames.mat");
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    const long before = peak_rss_kb();
    const std::string what = refusal(file);
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find("the variable at byte 128"), std::string::npos) << what;
    EXPECT_NE(what.find("declares more than 1000000 arrays"), std::string::npos) << what;
    EXPECT_LT(peak_rss_kb() - before, 256 * 1024) << "matio listed the declared arrays";
}

// The other fuzz finds: a struct whose field data matio could not allocate (reading a field
// crashed inside matio), and a struct array of millions of elements. Both are refused with an
// error naming the file; neither crashes nor takes the memory it declares.
TEST(MatHostile, OtherFuzzFindsAreRefusedWithTheFileNamed) {
    for (const char* name :
         {"regression-struct-fields-unallocated.mat", "regression-struct-array-millions.mat"}) {
        SCOPED_TRACE(name);
        const auto file = seed(name);
        ASSERT_TRUE(std::filesystem::exists(file)) << file;
        const std::string what = refusal(file);
        EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    }
}
