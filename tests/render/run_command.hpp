#pragma once
// Runs a shell command and captures its standard output (for poppler, validators, ...).
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace imuwb::test {

// Standard output of a shell command; `code` gets its exit status.
inline std::string run_command(const std::string& cmd, int* code = nullptr) {
    std::string out;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return out;
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0)
        out.append(buf, n);
    const int st = pclose(p);
    if (code) *code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return out;
}

}  // namespace imuwb::test
