#pragma once
// Column access for bag2 tests: a missing channel is a test failure, not a null dereference.
#include <vector>

#include <gtest/gtest.h>

#include "imuwb/session/session.hpp"

namespace imuwb::bag2::test {

inline std::vector<double> col(const session::Session& s, const char* name) {
    static const std::vector<double> empty;
    const auto* c = s.find(name);
    if (c == nullptr) {
        ADD_FAILURE() << "no channel " << name;
        return empty;
    }
    return c->values.to_vector();
}

}  // namespace imuwb::bag2::test
