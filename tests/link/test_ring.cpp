// SpscRing: order, capacity, overflow counting, and a producer/consumer thread pair.
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "imuwb/link/ring.hpp"

using imuwb::link::SpscRing;

TEST(SpscRing, CapacityIsRoundedUpToAPowerOfTwo) {
    EXPECT_EQ(SpscRing<int>(5).capacity(), 8u);
    EXPECT_EQ(SpscRing<int>(8).capacity(), 8u);
    EXPECT_EQ(SpscRing<int>(0).capacity(), 2u);
}

TEST(SpscRing, KeepsOrderAndCountsOverflowsWhenFull) {
    SpscRing<int> r(4);
    for (int i = 0; i < 6; ++i)
        r.push(i);
    EXPECT_EQ(r.size(), 4u);
    EXPECT_EQ(r.overflows(), 2u);
    std::vector<int> out;
    EXPECT_EQ(r.pop_all(out), 4u);
    EXPECT_EQ(out, (std::vector<int>{0, 1, 2, 3}));
    EXPECT_TRUE(r.push(9));
    out.clear();
    r.pop_all(out);
    EXPECT_EQ(out, (std::vector<int>{9}));
    EXPECT_EQ(r.overflows(), 2u);
}

TEST(SpscRing, DrainMovesOwningElements) {
    SpscRing<std::string> r(8);
    r.push(std::string(100, 'a'));
    r.push("b");
    std::vector<std::string> got;
    r.drain([&](std::string&& s) { got.push_back(std::move(s)); });
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got[0].size(), 100u);
    EXPECT_EQ(got[1], "b");
    EXPECT_EQ(r.size(), 0u);
}

TEST(SpscRing, ProducerAndConsumerThreadsLoseNothingBeyondTheCountedOverflows) {
    SpscRing<std::uint64_t> r(256);
    constexpr std::uint64_t kN = 200000;
    std::thread producer([&] {
        for (std::uint64_t i = 0; i < kN; ++i)
            r.push(i);
    });
    std::uint64_t received = 0, last = 0;
    bool ordered = true, first = true;
    while (true) {
        const bool producer_done = received + r.overflows() >= kN;
        r.drain([&](std::uint64_t&& v) {
            if (!first && v <= last) ordered = false;
            first = false;
            last = v;
            ++received;
        });
        if (producer_done && r.size() == 0) break;
    }
    producer.join();
    received += r.drain([](std::uint64_t&&) {});
    EXPECT_TRUE(ordered);
    EXPECT_EQ(received + r.overflows(), kN);
}
