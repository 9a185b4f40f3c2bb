// Registers 23/25/84 (protocol/compensation.hpp): the manual's example replies (checksums checked
// by sensor-calibration.md section 6.3), the "%f" write text, the read-back comparison.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "imuwb/protocol/compensation.hpp"
#include "imuwb/protocol/registers.hpp"

namespace p = imuwb::protocol;

TEST(Compensation, TheManualsExampleRepliesAreIdentityAndZero) {
    for (const char* line :
         {"$VNRRG,23,1,0,0,0,1,0,0,0,1,0,0,0*73", "$VNRRG,25,1,0,0,0,1,0,0,0,1,0,0,0*75",
          "$VNRRG,84,1,0,0,0,1,0,0,0,1,0,0,0*7E"}) {
        p::RegisterReply r;
        std::string err;
        ASSERT_TRUE(p::parse_register_reply(line, r, &err)) << line << ": " << err;
        EXPECT_TRUE(p::is_compensation_register(r.id));
        p::Compensation c;
        c.b[0] = 5;  // overwritten
        ASSERT_TRUE(p::parse_compensation(r.values, c, &err)) << err;
        EXPECT_TRUE(c.is_identity()) << line;
    }
    // A bad checksum is refused before the values are looked at (printed under register 47, with
    // id 46: its checksum matches 46).
    p::RegisterReply r;
    EXPECT_TRUE(p::parse_register_reply("$VNRRG,46,1,0,0,0,1,0,0,0,1,0,0,0*70", r));
    EXPECT_EQ(r.id, 46);
    EXPECT_FALSE(p::is_compensation_register(46));
    EXPECT_FALSE(p::parse_register_reply("$VNRRG,47,1,0,0,0,1,0,0,0,1,0,0,0*70", r));
}

TEST(Compensation, SignedFirmwareNumbersParseAndBadFieldsAreNamed) {
    p::Compensation c;
    std::string err;
    ASSERT_TRUE(p::parse_compensation(
        "+0.935385,-0.039207,+0.000051,-0.039207,+1.062875,+0.000170,+0.000051,+0.000170,"
        "+1.007395,+0.120090,-0.069945,+0.039594",
        c, &err))
        << err;
    EXPECT_DOUBLE_EQ(c.c[4], 1.062875);
    EXPECT_DOUBLE_EQ(c.b[1], -0.069945);
    EXPECT_FALSE(p::parse_compensation("1,0,0,0,1,0,0,0,1,0,0", c, &err));
    EXPECT_NE(err.find("expected 12 fields"), std::string::npos) << err;
    EXPECT_NE(err.find("got 11"), std::string::npos) << err;
    EXPECT_FALSE(p::parse_compensation("1,0,0,0,1,0,0,0,1,0,x,0", c, &err));
    EXPECT_NE(err.find("field 11 (B2)"), std::string::npos) << err;
    EXPECT_FALSE(p::parse_compensation("1,0,0,0,1,0,0,0,nan,0,0,0", c, &err));
    EXPECT_NE(err.find("C33"), std::string::npos) << err;
    EXPECT_FALSE(p::parse_compensation("", c, &err));
    EXPECT_NE(err.find("got 0"), std::string::npos) << err;
}

TEST(Compensation, WriteTextIsSixDecimalsWithoutNegativeZero) {
    p::Compensation c;
    c.c[1] = -1e-9;  // rounds to zero: printed "0.000000", not "-0.000000"
    c.b = {0.1200900426, -0.0699451619, 3.9e-7};
    const auto text = p::format_compensation(c);
    ASSERT_TRUE(text);
    EXPECT_EQ(*text,
              "1.000000,0.000000,0.000000,0.000000,1.000000,0.000000,0.000000,0.000000,1.000000,"
              "0.120090,-0.069945,0.000000");
    std::string err;
    c.b[2] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(p::format_compensation(c, &err));
    EXPECT_NE(err.find("B3"), std::string::npos) << err;
    c.b[2] = 0;
    c.c[8] = 2e5;
    EXPECT_FALSE(p::format_compensation(c, &err));
    EXPECT_NE(err.find("C33"), std::string::npos) << err;
}

TEST(Compensation, ReadBackMatchesToThePrintedPrecisionOnly) {
    p::Compensation w;
    w.c = {0.935385, -0.039207, 0.000051, -0.039207, 1.062875,
           0.00017,  0.000051,  0.00017,  1.007395};
    w.b = {0.12009, -0.069945, 0.039594};
    // What a unit holding single-precision floats prints back.
    p::Compensation r = w;
    for (auto& v : r.c)
        v = static_cast<double>(static_cast<float>(v));
    for (auto& v : r.b)
        v = static_cast<double>(static_cast<float>(v));
    EXPECT_TRUE(p::compensation_matches(w, r));
    // One digit off in the sixth decimal is still the printed value's rounding ...
    r.b[1] += 0.9e-6;
    EXPECT_TRUE(p::compensation_matches(w, r));
    // ... three are not.
    r.b[1] += 2e-6;
    EXPECT_FALSE(p::compensation_matches(w, r));
    EXPECT_NEAR(p::compensation_difference(w, r), 2.9e-6, 1e-7);
}
