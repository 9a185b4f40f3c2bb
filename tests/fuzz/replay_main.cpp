// Replays files through a libFuzzer target without libFuzzer: each argument is a file or a
// folder (searched recursively; absent folders are skipped with a note). Besides each whole file,
// it also feeds the file's first bytes and its prefixes cut at a few offsets, so that truncation
// paths run too. Exit status 0 when every input was processed (a crash fails the test).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

constexpr std::size_t kMaxInput = 8u << 20;  // larger files are fed as their first 8 MiB

std::size_t run_file(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.size() > kMaxInput) bytes.resize(kMaxInput);
    const auto* d = reinterpret_cast<const std::uint8_t*>(bytes.data());
    LLVMFuzzerTestOneInput(d, bytes.size());
    std::size_t runs = 1;
    for (std::size_t cut : {std::size_t{1}, std::size_t{7}, std::size_t{64}, std::size_t{333},
                            bytes.size() / 2, bytes.size() > 0 ? bytes.size() - 1 : 0}) {
        if (cut < bytes.size()) {
            LLVMFuzzerTestOneInput(d, cut);
            ++runs;
        }
    }
    return runs;
}

}  // namespace

int main(int argc, char** argv) {
    std::size_t files = 0, runs = 0;
    for (int i = 1; i < argc; ++i) {
        const std::filesystem::path arg = argv[i];
        if (std::filesystem::is_regular_file(arg)) {
            runs += run_file(arg);
            ++files;
        } else if (std::filesystem::is_directory(arg)) {
            for (const auto& e : std::filesystem::recursive_directory_iterator(arg)) {
                if (!e.is_regular_file()) continue;
                runs += run_file(e.path());
                ++files;
            }
        } else {
            // Under CI (CI=true) every input folder must be there (tests/support/test_data.hpp).
            const char* ci = std::getenv("CI");
            if (ci && std::string(ci) == "true") {
                std::printf("error: %s not found (required under CI)\n", arg.c_str());
                return 1;
            }
            std::printf("note: %s not found, skipped\n", arg.c_str());
        }
    }
    std::printf("replayed %zu files in %zu runs\n", files, runs);
    if (files == 0) {
        std::printf("error: no input files at all\n");
        return 1;
    }
    return 0;
}
