// Fuzz target: the session-format reader (header, records, trailer) on arbitrary bytes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_memfd.hpp"
#include "imuwb/session/format.hpp"
#include "imuwb/session/reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // Every line as a record on its own.
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    imuwb::session::format::Record rec;
    std::string err;
    std::size_t pos = 0;
    for (int k = 0; k < 64 && pos < text.size(); ++k) {
        auto nl = text.find('\n', pos);
        if (nl == std::string_view::npos) nl = text.size();
        if (imuwb::session::format::parse_record(text.substr(pos, nl - pos), rec, err))
            (void)imuwb::session::format::received_bytes(rec);
        pos = nl + 1;
    }
    // The whole input as a file (in memory, no disk).
    if (const imuwb::fuzz::MemFile f(data, size, "fuzz_session"); f.ok()) {
        auto r = imuwb::session::load_session(f.path());
        if (r.ok() && r.session.size() > 0) (void)r.session.duration_s();
    }
    return 0;
}
