// Helpers shared by the session tests (one home: they are compiled together in unity batches).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include "imuwb/session/session.hpp"

namespace imuwb::test {

// The channel `n` of `s`; throws (failing the test) when it is missing.
inline const imuwb::session::Channel& ch(const imuwb::session::Session& s, std::string_view n) {
    const imuwb::session::Channel* c = s.find(n);
    if (!c) throw std::runtime_error("no channel " + std::string(n));
    return *c;
}

}  // namespace imuwb::test
