#pragma once
// Helpers shared by the simulator tests.
#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include "imuwb/sim/virtual_vn100.hpp"

namespace imuwb::sim::test {

using namespace std::chrono_literals;

// A device with async output off (only replies come back), unless `type` says otherwise.
inline SimOptions quiet_options(std::string type = "OFF") {
    SimOptions o;
    o.async_type = std::move(type);
    return o;
}

// Sends `command` (as given, no line ending added), lets 20 ms pass, returns what came back.
inline std::string ask(VirtualVn100& dev, std::string_view command,
                       std::chrono::nanoseconds wait = 20ms) {
    dev.write(command);
    dev.advance(wait);
    return dev.read();
}

// The lines of `bytes` without their CR LF.
inline std::vector<std::string> lines_of(std::string_view bytes) {
    std::vector<std::string> v;
    std::size_t pos = 0;
    while (pos < bytes.size()) {
        auto e = bytes.find("\r\n", pos);
        if (e == std::string_view::npos) {
            v.emplace_back(bytes.substr(pos));
            break;
        }
        v.emplace_back(bytes.substr(pos, e - pos));
        pos = e + 2;
    }
    return v;
}

}  // namespace imuwb::sim::test
