// The column cache's file (column_cache.hpp): written once after a decode, mapped on every open
// after that.
#include "imuwb/session/column_cache.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "imuwb/common/fnv1a.hpp"
#include "imuwb/common/huge_pages.hpp"

namespace imuwb::session {

namespace {

constexpr char kMagic[8] = {'I', 'M', 'U', 'W', 'B', 'C', 'C', '\n'};
constexpr std::size_t kPrefix = 24;
constexpr std::uint64_t kAlign = 4096;
constexpr std::size_t kEnds = 64 * 1024;

using json = nlohmann::json;

struct Fd {
    int fd = -1;
    explicit Fd(int f) : fd(f) {}
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
};

std::string errno_text() {
    return std::strerror(errno);
}

// Up to `n` bytes at `off` (fewer only at the end of the file); -1 on a read error.
long read_at(int fd, void* buf, std::size_t n, std::uint64_t off) {
    std::size_t done = 0;
    while (done < n) {
        const ssize_t r =
            ::pread(fd, static_cast<char*>(buf) + done, n - done, static_cast<off_t>(off + done));
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) return -1;
        if (r == 0) break;
        done += static_cast<std::size_t>(r);
    }
    return static_cast<long>(done);
}

bool write_at(int fd, const void* buf, std::size_t n, std::uint64_t off) {
    const auto* p = static_cast<const char*>(buf);
    while (n > 0) {
        const std::size_t step = std::min<std::size_t>(n, std::size_t{1} << 30);
        const ssize_t w = ::pwrite(fd, p, step, static_cast<off_t>(off));
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) return false;
        p += w;
        off += static_cast<std::uint64_t>(w);
        n -= static_cast<std::size_t>(w);
    }
    return true;
}

std::uint64_t align_up(std::uint64_t v) {
    return (v + kAlign - 1) / kAlign * kAlign;
}

void put_u32(unsigned char* p, std::uint32_t v) {
    for (int i = 0; i < 4; ++i)
        p[i] = static_cast<unsigned char>(v >> (8 * i));
}
void put_u64(unsigned char* p, std::uint64_t v) {
    for (int i = 0; i < 8; ++i)
        p[i] = static_cast<unsigned char>(v >> (8 * i));
}
std::uint32_t get_u32(const unsigned char* p) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i)
        v = (v << 8) | p[i];
    return v;
}
std::uint64_t get_u64(const unsigned char* p) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i)
        v = (v << 8) | p[i];
    return v;
}

json key_json(const CacheKey& k) {
    return {{"size", k.size},
            {"mtime_ns", k.mtime_ns},
            {"inode", k.inode},
            {"ends_hash", k.ends_hash},
            {"options", k.options}};
}

json device_json(const DeviceInfo& d) {
    return {{"model", d.model},
            {"hardware_revision", d.hardware_revision},
            {"serial", d.serial},
            {"firmware", d.firmware}};
}

// The header of `s` with its arrays laid out from `data_start`; `end` is the file's size.
json header_json(const Session& s, const CacheKey& key, std::uint64_t data_start,
                 std::uint64_t& end) {
    std::uint64_t at = data_start;
    auto place = [&](std::uint64_t bytes) {
        const std::uint64_t off = at;
        at = align_up(at + bytes);
        return off;
    };
    json h;
    h["key"] = key_json(key);
    h["source_path"] = s.source_path;
    h["rate_hz"] = s.rate_hz;
    h["device"] = device_json(s.device);
    h["metadata"] = s.metadata;
    h["report"] = to_json(s.report);
    h["time"] = {{"offset", place(s.time_s.size() * sizeof(double))}, {"n", s.time_s.size()}};
    json chans = json::array();
    for (const auto& c : s.channels)
        chans.push_back({{"name", c.name},
                         {"quantity", static_cast<int>(c.quantity)},
                         {"unit", c.unit},
                         {"storage", c.values.is_f32() ? "f32" : "f64"},
                         {"offset", place(c.values.bytes())},
                         {"n", c.values.size()}});
    h["channels"] = std::move(chans);
    end = at;
    return h;
}

struct Bad : std::runtime_error {
    using std::runtime_error::runtime_error;
};

const json& field(const json& obj, const char* name, json::value_t type) {
    const auto it = obj.find(name);
    const bool number = type == json::value_t::number_unsigned;
    if (it == obj.end() || (number ? !it->is_number_unsigned() : it->type() != type)) {
        // A signed integer that is not negative is also an unsigned one.
        if (it != obj.end() && number && it->is_number_integer() && it->get<std::int64_t>() >= 0)
            return *it;
        throw Bad(std::string("header field '") + name + "' is missing or of the wrong type");
    }
    return *it;
}
std::uint64_t u64(const json& obj, const char* name) {
    const json& v = field(obj, name, json::value_t::number_unsigned);
    return v.is_number_unsigned() ? v.get<std::uint64_t>()
                                  : static_cast<std::uint64_t>(v.get<std::int64_t>());
}
std::string str(const json& obj, const char* name) {
    return field(obj, name, json::value_t::string).get<std::string>();
}

CacheKey key_from(const json& k) {
    if (!k.is_object()) throw Bad("header field 'key' is not an object");
    CacheKey key;
    key.size = u64(k, "size");
    const auto it = k.find("mtime_ns");
    if (it == k.end() || !it->is_number_integer())
        throw Bad("header field 'mtime_ns' is missing or of the wrong type");
    key.mtime_ns = it->get<std::int64_t>();
    key.inode = u64(k, "inode");
    key.ends_hash = u64(k, "ends_hash");
    key.options = str(k, "options");
    return key;
}

LoadReport report_from(const json& r) {
    if (!r.is_object()) throw Bad("header field 'report' is not an object");
    LoadReport rep;
    rep.loader = str(r, "loader");
    rep.clock = str(r, "clock");
    for (const auto& w : field(r, "warnings", json::value_t::array)) {
        if (!w.is_string()) throw Bad("a warning in the header is not a string");
        rep.warnings.push_back(w.get<std::string>());
    }
    rep.lines_total = u64(r, "lines_total");
    rep.lines_good = u64(r, "lines_good");
    rep.lines_bad = u64(r, "lines_bad");
    rep.gaps = u64(r, "gaps");
    rep.missing_samples = u64(r, "missing_samples");
    rep.duplicates = u64(r, "duplicates");
    rep.non_monotonic = u64(r, "non_monotonic");
    rep.closed_cleanly = field(r, "closed_cleanly", json::value_t::boolean).get<bool>();
    return rep;
}

// An array's place, checked against the file: [offset, offset + n * elem) inside the data part.
struct Place {
    std::uint64_t offset = 0, n = 0, bytes = 0;
};
Place place_from(const json& a, std::size_t elem, std::uint64_t data_start,
                 std::uint64_t file_bytes, const std::string& what) {
    if (!a.is_object()) throw Bad(what + ": not an object");
    Place p;
    p.offset = u64(a, "offset");
    p.n = u64(a, "n");
    if (p.n > std::numeric_limits<std::uint64_t>::max() / elem)
        throw Bad(what + ": " + std::to_string(p.n) + " samples overflow");
    p.bytes = p.n * elem;
    if (p.offset % kAlign != 0 || p.offset < data_start)
        throw Bad(what + ": its array at byte " + std::to_string(p.offset) +
                  " is not on a 4096-byte boundary after the header");
    if (p.offset > file_bytes || p.bytes > file_bytes - p.offset)
        throw Bad(what + ": its array at byte " + std::to_string(p.offset) + " of " +
                  std::to_string(p.bytes) + " bytes runs past the end of the file (" +
                  std::to_string(file_bytes) + " bytes)");
    return p;
}

}  // namespace

std::optional<CacheKey> cache_key_of(const std::filesystem::path& source, std::string options,
                                     std::string* why) {
    auto fail = [&](const std::string& m) -> std::optional<CacheKey> {
        if (why) *why = source.string() + ": " + m;
        return std::nullopt;
    };
    const Fd f(::open(source.c_str(), O_RDONLY | O_CLOEXEC));
    if (f.fd < 0) return fail(errno_text());
    struct stat st {};
    if (::fstat(f.fd, &st) != 0) return fail(errno_text());
    if (!S_ISREG(st.st_mode)) return fail("not a regular file");
    CacheKey k;
    k.size = static_cast<std::uint64_t>(st.st_size);
    k.mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
    k.inode = static_cast<std::uint64_t>(st.st_ino);
    std::vector<unsigned char> buf(kEnds);
    std::uint64_t h = kFnv1aBasis;
    const long a = read_at(f.fd, buf.data(), kEnds, 0);
    if (a < 0) return fail(errno_text());
    h = fnv1a(h, buf.data(), static_cast<std::size_t>(a));
    const std::uint64_t tail = k.size > kEnds ? k.size - kEnds : 0;
    const long b = read_at(f.fd, buf.data(), kEnds, tail);
    if (b < 0) return fail(errno_text());
    k.ends_hash = fnv1a(h, buf.data(), static_cast<std::size_t>(b));
    k.options = std::move(options);
    return k;
}

CacheRead read_column_cache(const std::filesystem::path& cache, const CacheKey* expect,
                            bool read_time) {
    CacheRead out;
    const std::string name = cache.string();
    try {
        const Fd f(::open(cache.c_str(), O_RDONLY | O_CLOEXEC));
        if (f.fd < 0) throw Bad(errno_text());
        struct stat st {};
        if (::fstat(f.fd, &st) != 0) throw Bad(errno_text());
        if (!S_ISREG(st.st_mode)) throw Bad("not a regular file");
        const auto file_bytes = static_cast<std::uint64_t>(st.st_size);
        std::array<unsigned char, kPrefix> pre{};
        if (read_at(f.fd, pre.data(), kPrefix, 0) != static_cast<long>(kPrefix))
            throw Bad("shorter than the 24-byte prefix");
        if (std::memcmp(pre.data(), kMagic, sizeof kMagic) != 0)
            throw Bad("byte 0: not a column cache (no \"IMUWBCC\" magic)");
        const std::uint32_t version = get_u32(pre.data() + 8);
        if (version != kColumnCacheVersion)
            throw Bad("byte 8: format version " + std::to_string(version) + ", expected " +
                      std::to_string(kColumnCacheVersion));
        const std::uint32_t hbytes = get_u32(pre.data() + 12);
        if (hbytes > kMaxHeaderBytes || kPrefix + hbytes > file_bytes)
            throw Bad("byte 12: a header of " + std::to_string(hbytes) +
                      " bytes does not fit in the file (" + std::to_string(file_bytes) + " bytes)");
        const std::uint64_t written = get_u64(pre.data() + 16);
        if (written != file_bytes)
            throw Bad("byte 16: written as " + std::to_string(written) + " bytes, but " +
                      std::to_string(file_bytes) + " are there (cut or grown)");
        std::vector<std::uint8_t> hb(hbytes);
        if (read_at(f.fd, hb.data(), hbytes, kPrefix) != static_cast<long>(hbytes))
            throw Bad("byte 24: the header cannot be read");
        const json h = json::from_cbor(hb, true, false);
        if (h.is_discarded() || !h.is_object())
            throw Bad("byte 24: the header is not a CBOR object");
        out.key = key_from(field(h, "key", json::value_t::object));
        if (expect && !(out.key == *expect))
            throw Bad("stale: made from another source or options");
        const std::uint64_t data_start = kPrefix + hbytes;

        Session s;
        s.source_path = str(h, "source_path");
        const json& rate = field(h, "rate_hz", json::value_t::number_float);
        s.rate_hz = rate.get<double>();
        const json& dev = field(h, "device", json::value_t::object);
        s.device.model = str(dev, "model");
        s.device.hardware_revision = str(dev, "hardware_revision");
        s.device.serial = str(dev, "serial");
        s.device.firmware = str(dev, "firmware");
        s.metadata = field(h, "metadata", json::value_t::object);
        s.report = report_from(field(h, "report", json::value_t::object));
        const Place t = place_from(field(h, "time", json::value_t::object), sizeof(double),
                                   data_start, file_bytes, "the time column");
        const json& chans = field(h, "channels", json::value_t::array);
        std::vector<Place> places;
        for (const auto& c : chans) {
            if (!c.is_object()) throw Bad("a channel in the header is not an object");
            Channel ch;
            ch.name = str(c, "name");
            const std::uint64_t q = u64(c, "quantity");
            if (q > static_cast<std::uint64_t>(Quantity::Other))
                throw Bad("channel '" + ch.name + "': quantity " + std::to_string(q) +
                          " is not one of 0.." + std::to_string(static_cast<int>(Quantity::Other)));
            ch.quantity = static_cast<Quantity>(q);
            ch.unit = str(c, "unit");
            const std::string storage = str(c, "storage");
            if (storage != "f32" && storage != "f64")
                throw Bad("channel '" + ch.name + "': storage '" + storage +
                          "', expected f32 or f64");
            const bool f32 = storage == "f32";
            const Place p = place_from(c, f32 ? sizeof(float) : sizeof(double), data_start,
                                       file_bytes, "channel '" + ch.name + "'");
            if (p.n != t.n)
                throw Bad("channel '" + ch.name + "' has " + std::to_string(p.n) +
                          " samples, the time column " + std::to_string(t.n));
            ch.values = Column(f32 ? Column::Storage::F32 : Column::Storage::F64);
            s.channels.push_back(std::move(ch));
            places.push_back(p);
        }
        if (read_time) {
            if (t.n > s.time_s.max_size()) throw Bad("the time column is too long");
            // Huge pages before the first touch: 4 KiB faults on a day's 138 MB cost more than
            // reading it (huge_pages.hpp).
            s.time_s.reserve(static_cast<std::size_t>(t.n));
            advise_huge_pages(s.time_s.data(), t.bytes);
            s.time_s.resize(static_cast<std::size_t>(t.n));
            if (read_at(f.fd, s.time_s.data(), t.bytes, t.offset) != static_cast<long>(t.bytes))
                throw Bad("byte " + std::to_string(t.offset) + ": the time column cannot be read");
        }
        for (std::size_t i = 0; i < places.size(); ++i) {
            const Place& p = places[i];
            if (p.bytes == 0) continue;
            void* m =
                ::mmap(nullptr, p.bytes, PROT_READ, MAP_SHARED, f.fd, static_cast<off_t>(p.offset));
            if (m == MAP_FAILED)
                throw Bad("byte " + std::to_string(p.offset) + ": mmap: " + errno_text());
            ::madvise(m, p.bytes, MADV_SEQUENTIAL);
            auto map = std::make_shared<const ColumnMapping>(m, p.bytes);
            Channel& ch = s.channels[i];
            ch.values = Column::mapped(std::move(map), ch.values.storage(), p.n);
        }
        out.session = std::move(s);
        out.ok = true;
    } catch (const Bad& e) {
        out.why = name + ": " + e.what();
    } catch (const json::exception& e) {
        out.why = name + ": the header: " + e.what();
    } catch (const std::bad_alloc&) {
        out.why = name + ": out of memory reading the header";
    }
    return out;
}

std::string write_column_cache(const std::filesystem::path& cache, const Session& s,
                               const CacheKey& key, const std::atomic<bool>* cancel) {
    for (const auto& c : s.channels)
        if (c.values.size() != s.time_s.size())
            return cache.string() + ": channel '" + c.name + "' has " +
                   std::to_string(c.values.size()) + " samples, the time column " +
                   std::to_string(s.time_s.size());
    if (!s.metadata.is_object())
        return cache.string() + ": the session's metadata is not a JSON object";
    // Lay the arrays out after the header; the header holds their offsets, so repeat until the
    // header fits before the first one.
    std::vector<std::uint8_t> hb;
    std::uint64_t data_start = kAlign, end = 0;
    try {
        for (;;) {
            const json h = header_json(s, key, data_start, end);
            hb = json::to_cbor(h);
            const std::uint64_t need = align_up(kPrefix + hb.size());
            if (need <= data_start) {
                // What is read back must be what was written (a NaN in the metadata is not).
                const json back = json::from_cbor(hb, true, false);
                if (back.is_discarded() || back != h)
                    return cache.string() + ": the session's metadata does not survive CBOR";
                break;
            }
            data_start = need;
        }
    } catch (const json::exception& e) {
        return cache.string() + ": the header: " + e.what();
    }
    if (hb.size() > kMaxHeaderBytes) return cache.string() + ": the header is too large";
    // The header is padded to data_start; CBOR readers stop at the object's end, so the header
    // length written is the CBOR's own.
    static std::atomic<unsigned> counter{0};
    const std::filesystem::path tmp =
        cache.parent_path() / ("." + cache.filename().string() + ".tmp-" +
                               std::to_string(::getpid()) + "-" + std::to_string(counter++));
    const Fd f(::open(tmp.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0644));
    if (f.fd < 0) return tmp.string() + ": " + errno_text();
    auto fail = [&](const std::string& what) {
        const std::string m = tmp.string() + ": " + what + ": " + errno_text();
        ::unlink(tmp.c_str());
        return m;
    };
    std::array<unsigned char, kPrefix> pre{};
    std::memcpy(pre.data(), kMagic, sizeof kMagic);
    put_u32(pre.data() + 8, kColumnCacheVersion);
    put_u32(pre.data() + 12, static_cast<std::uint32_t>(hb.size()));
    put_u64(pre.data() + 16, end);
    if (!write_at(f.fd, pre.data(), kPrefix, 0) || !write_at(f.fd, hb.data(), hb.size(), kPrefix))
        return fail("write");
    std::uint64_t at = data_start;
    if (!write_at(f.fd, s.time_s.data(), s.time_s.size() * sizeof(double), at))
        return fail("write");
    at = align_up(at + s.time_s.size() * sizeof(double));
    auto cancelled = [&] {
        if (!cancel || !cancel->load(std::memory_order_relaxed)) return false;
        ::unlink(tmp.c_str());
        return true;
    };
    for (const auto& c : s.channels) {
        if (cancelled()) return tmp.string() + ": cancelled";
        const void* p = c.values.is_f32() ? static_cast<const void*>(c.values.f32().data())
                                          : static_cast<const void*>(c.values.f64().data());
        if (!write_at(f.fd, p, c.values.bytes(), at)) return fail("write");
        c.values.drop_resident();  // a spilled column's pages were read only to be written
        at = align_up(at + c.values.bytes());
    }
    if (cancelled()) return tmp.string() + ": cancelled";  // before the (long) sync too
    if (::ftruncate(f.fd, static_cast<off_t>(end)) != 0) return fail("ftruncate");
    // On disk before it replaces anything: a crash must leave the old cache or the whole new one,
    // never a renamed file whose samples were not yet written.
    if (::fdatasync(f.fd) != 0) return fail("fdatasync");
    if (::rename(tmp.c_str(), cache.c_str()) != 0) return fail("rename to " + cache.string());
    return {};
}

}  // namespace imuwb::session
