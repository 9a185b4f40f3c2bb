#pragma once
// Two columns equal sample for sample and in storage, a NaN equal to a NaN (Column's operator==
// treats NaN as unequal, as doubles do): the spill and column-cache tests.
#include <bit>
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "imuwb/session/column.hpp"

namespace imuwb::test {

inline ::testing::AssertionResult same_samples(const session::Column& a, const session::Column& b) {
    if (a.size() != b.size())
        return ::testing::AssertionFailure() << a.size() << " samples against " << b.size();
    if (a.storage() != b.storage()) return ::testing::AssertionFailure() << "storage differs";
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i]) &&
            !(std::isnan(a[i]) && std::isnan(b[i])))
            return ::testing::AssertionFailure()
                   << "sample " << i << ": " << a[i] << " against " << b[i];
    return ::testing::AssertionSuccess();
}

}  // namespace imuwb::test
