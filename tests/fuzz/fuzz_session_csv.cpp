// Fuzz target: CSV / numeric text import and the raw VectorNav importer on arbitrary bytes.
// Differential too: the streaming file loader (blocks, the fast path for rows of plain numbers)
// must give what the line-by-line reader of the same text gives, to the bit and to the warning;
// any difference aborts (a finding).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "fuzz_memfd.hpp"
#include "imuwb/session/csv.hpp"
#include "imuwb/session/raw.hpp"

namespace {

void differ(const char* what) {
    std::fprintf(stderr, "fuzz_session_csv: the file loader and the text loader differ: %s\n",
                 what);
    std::abort();
}

void compare(const imuwb::session::LoadResult& a, const imuwb::session::LoadResult& b) {
    if (a.ok() != b.ok()) differ("one loaded, the other did not");
    if (!a.ok()) {
        if (a.message != b.message) differ("error messages");
        return;
    }
    const auto& x = a.session;
    const auto& y = b.session;
    if (x.size() != y.size() || x.channels.size() != y.channels.size()) differ("sizes");
    if (x.report.warnings != y.report.warnings) differ("warnings");
    if (x.report.lines_total != y.report.lines_total || x.report.lines_bad != y.report.lines_bad)
        differ("line counts");
    for (std::size_t i = 0; i < x.size(); ++i)
        if (!(x.time_s[i] == y.time_s[i]) && !(std::isnan(x.time_s[i]) && std::isnan(y.time_s[i])))
            differ("times");
    for (std::size_t c = 0; c < x.channels.size(); ++c) {
        if (x.channels[c].name != y.channels[c].name) differ("channel names");
        for (std::size_t i = 0; i < x.size(); ++i) {
            const double u = x.channels[c].values[i], v = y.channels[c].values[i];
            if (!(u == v) && !(std::isnan(u) && std::isnan(v))) differ("values");
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    auto r = imuwb::session::load_csv_text(text, "fuzz.csv");
    if (r.ok()) {
        std::ostringstream os;
        imuwb::session::write_csv(r.session, os);
    }
    // The same bytes as a file (an anonymous one in memory).
    if (const imuwb::fuzz::MemFile f(data, size, "fuzz_csv"); f.ok()) {
        imuwb::session::CsvOptions one;
        one.threads = 1;
        compare(imuwb::session::load_csv_text(text, f.path(), one),
                imuwb::session::load_csv(f.path(), one));
    }
    imuwb::session::CsvOptions o;
    o.delimiter = ' ';
    o.has_header = false;
    (void)imuwb::session::load_csv_text(text.substr(0, 4096), "fuzz.txt", o);
    (void)imuwb::session::load_vectornav_raw_bytes(text, "fuzz.bin");
    return 0;
}
