#pragma once
// Runs `imuwb ARGS...` in-process (imuwb::cli::run), capturing its output.
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli.hpp"

namespace imuwb::test {

struct CliRun {
    int code = -1;
    std::string out, err;
};

inline CliRun imuwb_run(const std::vector<std::string>& args) {
    std::ostringstream out, err;
    CliRun r;
    r.code = cli::run(args, out, err);
    r.out = out.str();
    r.err = err.str();
    return r;
}

}  // namespace imuwb::test
