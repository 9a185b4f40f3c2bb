// Loader warnings grouped by kind (session/warnings.hpp), on the warnings a real load makes.
#include <gtest/gtest.h>

#include "imuwb/session/csv.hpp"
#include "imuwb/session/warnings.hpp"

using namespace imuwb::session;

TEST(Warnings, TheKindIsTheTextWithItsNumbersBlanked) {
    EXPECT_EQ(warning_kind("f.bag: message 12 at 3.5 s: no data"),
              "f.bag: message # at #.# s: no data");
    EXPECT_EQ(warning_kind("run2.csv:1044: expected 4 fields"), "run#.csv:#: expected # fields");
    EXPECT_EQ(warning_kind(""), "");
    EXPECT_EQ(warning_kind("no digits"), "no digits");
}

TEST(Warnings, RepeatsOfAKindAreCountedAfterTheFirstFew) {
    std::vector<std::string> w;
    for (int i = 0; i < 50; ++i)
        w.push_back("b.bag: message " + std::to_string(i) + ": no angular_velocity");
    w.push_back("b.bag: topic /imu has no header stamps");
    w.push_back("b.bag: message 7: no angular_velocity");  // a late repeat joins its kind
    const auto c = collapse_warnings(w, 3);
    ASSERT_EQ(c.size(), 5u);
    EXPECT_EQ(c[0], w[0]);
    EXPECT_EQ(c[2], w[2]);
    EXPECT_EQ(c[3], "... and 48 more like the one above");
    EXPECT_EQ(c[4], "b.bag: topic /imu has no header stamps");
}

TEST(Warnings, NothingIsCountedThatCouldBeShown) {
    const std::vector<std::string> w = {"a 1", "a 2", "a 3", "a 4", "b"};
    EXPECT_EQ(collapse_warnings(w, 3), w);  // four of a kind: the fourth is shown, not counted
    EXPECT_TRUE(collapse_warnings({}, 3).empty());
}

// What the CSV loader says about a file with a short row on every tenth line: one kind of
// warning listed 20 times, plus its own count of those it held back.
TEST(Warnings, ALoadsRepeatedProblemsReadAsOneKind) {
    std::string text = "t,gyro_x,gyro_y\n";
    for (int i = 0; i < 400; ++i)
        text += i % 10 == 3 ? "1.0,2.0\n" : std::to_string(0.01 * i) + ",0.1,0.2\n";
    const auto r = load_csv_text(text, "short.csv");
    ASSERT_TRUE(r.ok()) << r.message;
    const auto& w = r.session.report.warnings;
    ASSERT_GE(w.size(), 21u);
    const auto c = collapse_warnings(w);
    ASSERT_LT(c.size(), 8u);
    EXPECT_EQ(c[0], w[0]);
    EXPECT_NE(c[0].find("expected 3 fields, found 2"), std::string::npos) << c[0];
    EXPECT_EQ(c[3], "... and 17 more like the one above");
    bool held_back = false;
    for (const auto& x : c)
        held_back = held_back || x.find("20 more problem(s) not listed") != std::string::npos;
    EXPECT_TRUE(held_back);
}
