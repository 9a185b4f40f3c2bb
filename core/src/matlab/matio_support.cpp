#include "matlab/matio_support.hpp"

#include <array>
#include <cstring>
#include <fstream>

#include "imuwb/matlab/mat_file.hpp"
#include "matlab/reader.hpp"
#include "matlab/v5_scan.hpp"

namespace imuwb::matlab::detail {
namespace {

thread_local std::string t_log;

// Arrays (struct fields and cell elements included) one v5 variable may declare: far beyond any
// IMU recording (a 1x1 struct of columns, a matrix, a table), small enough that matio's listing
// of it stays within a few hundred MB.
constexpr std::uint64_t kMaxDeclaredArrays = 1'000'000;

void log_to_buffer(int level, char* message) {
    (void)level;
    if (!message) return;
    if (!t_log.empty()) t_log += "; ";
    if (t_log.size() < 2000) t_log += message;
}

std::uint32_t u32(const unsigned char* p, bool swap) {
    std::uint32_t v = 0;
    if (swap) {
        v = std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
    } else {
        v = std::uint32_t{p[3]} << 24 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[1]} << 8 | p[0];
    }
    return v;
}

[[noreturn]] void fail(const std::filesystem::path& f, const std::string& what) {
    throw MatError(f.string() + ": " + what);
}

}  // namespace

std::recursive_mutex& matio_mutex() {
    static std::recursive_mutex m;
    return m;
}

LogCapture::LogCapture() : lock_(matio_mutex()) {
    Mat_LogInitFunc("imuwb", &log_to_buffer);
    t_log.clear();
}

Fields struct_fields(const matvar_t* v, const std::string& where) {
    Fields out;
    if (!v || v->class_type != MAT_C_STRUCT) return out;
    auto* mv = const_cast<matvar_t*>(v);  // matio's getters are not const-correct
    const unsigned nf = Mat_VarGetNumberOfFields(mv);
    char* const* fn = Mat_VarGetStructFieldnames(mv);
    if (nf == 0 || !fn) return out;
    if (!v->data)
        throw MatError(where + ": a struct of " + std::to_string(nf) +
                       " fields whose field data matio could not read (its header declares more "
                       "than could be allocated)");
    for (unsigned i = 0; i < nf; ++i) {
        const matvar_t* x = Mat_VarGetStructFieldByIndex(mv, i, 0);
        if (x && fn[i]) out.emplace_back(fn[i], x);
    }
    return out;
}

std::string LogCapture::taken() {
    std::string s;
    s.swap(t_log);
    return s;
}

Kind prevalidate(const std::filesystem::path& file, std::uintmax_t& size_out) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) fail(file, "no such file");
    const std::uintmax_t size = std::filesystem::file_size(file, ec);
    if (ec) fail(file, "cannot read the file size: " + ec.message());
    size_out = size;
    std::ifstream in(file, std::ios::binary);
    if (!in) fail(file, "cannot open the file");
    std::array<unsigned char, 128> h{};
    if (size < h.size())
        fail(file, "too short for a MAT-file header (" + std::to_string(size) +
                       " bytes, a v5/v7.3 header is 128 bytes)");
    in.read(reinterpret_cast<char*>(h.data()), static_cast<std::streamsize>(h.size()));
    bool swap = false;
    if (h[126] == 'I' && h[127] == 'M')
        swap = false;
    else if (h[126] == 'M' && h[127] == 'I')
        swap = true;
    else
        fail(file,
             "not a MATLAB v5/v7.3 MAT-file (no endian indicator at bytes 126-127; "
             "MATLAB v4 files are not supported)");
    const unsigned version =
        swap ? (unsigned{h[124]} << 8 | h[125]) : (unsigned{h[125]} << 8 | h[124]);
    if (version == 0x0200) {
        // v7.3: an HDF5 file behind a 512-byte user block.
        static constexpr unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
        std::array<unsigned char, 8> s{};
        if (size < 520) fail(file, "v7.3 MAT-file truncated: no HDF5 superblock at byte 512");
        in.seekg(512);
        in.read(reinterpret_cast<char*>(s.data()), 8);
        if (!in || std::memcmp(s.data(), sig, 8) != 0)
            fail(file, "v7.3 MAT-file without an HDF5 signature at byte 512");
        return Kind::V73;
    }
    if (version != 0x0100)
        fail(file, "unsupported MAT-file version 0x" + std::to_string(version) +
                       " at bytes 124-125 (expected 0x0100 for v5 or 0x0200 for v7.3)");
    std::uintmax_t off = 128;
    while (off < size) {
        if (size - off < 8)
            fail(file, "truncated at byte " + std::to_string(off) + ": " +
                           std::to_string(size - off) +
                           " stray bytes where an 8-byte tag was expected");
        std::array<unsigned char, 8> tag{};
        in.seekg(static_cast<std::streamoff>(off));
        in.read(reinterpret_cast<char*>(tag.data()), 8);
        if (!in) fail(file, "read error at byte " + std::to_string(off));
        const std::uint32_t type = u32(tag.data(), swap);
        const std::uint32_t nbytes = u32(tag.data() + 4, swap);
        if (type != 14 && type != 15)
            fail(file, "unexpected element type " + std::to_string(type) + " at byte " +
                           std::to_string(off) + " (expected miMATRIX 14 or miCOMPRESSED 15)");
        std::uintmax_t end = off + 8 + nbytes;
        if (type == 14) end = (end + 7) / 8 * 8;
        if (off + 8 + nbytes > size)
            fail(file, "truncated at byte " + std::to_string(size) + ": the element at byte " +
                           std::to_string(off) + " declares " + std::to_string(nbytes) +
                           " bytes, " + std::to_string(off + 8 + nbytes - size) +
                           " more than the file holds");
        // What matio would allocate while listing this variable, counted first.
        v5_declared_arrays(in, off, type, nbytes, swap, kMaxDeclaredArrays,
                           file.string() + ": the variable at byte " + std::to_string(off));
        off = std::min(end, size);
    }
    return Kind::V5;
}

std::size_t element_count(const matvar_t* v, std::size_t max_elements, const std::string& where) {
    if (!v || v->rank < 0 || v->rank > 32 || (v->rank > 0 && !v->dims))
        throw MatError(where + ": invalid dimensions");
    std::size_t n = 1;
    for (int i = 0; i < v->rank; ++i) {
        const std::size_t d = v->dims[i];
        if (d != 0 && n > max_elements / d)
            throw MatError(where + ": dimensions too large for this file");
        n *= d;
    }
    if (n > max_elements) throw MatError(where + ": dimensions too large for this file");
    return n;
}

std::size_t tree_element_count(const matvar_t* v, std::size_t max_elements,
                               const std::string& where) {
    // Iterative walk (no recursion depth to exhaust), at most 64 levels, every element of
    // every struct field and cell counted against one budget.
    struct Item {
        const matvar_t* v;
        int depth;
    };
    std::vector<Item> todo{{v, 0}};
    std::size_t total = 0;
    while (!todo.empty()) {
        const Item it = todo.back();
        todo.pop_back();
        if (!it.v) continue;
        if (it.depth > 64) throw MatError(where + ": structs or cells nested deeper than 64");
        const std::size_t n = element_count(it.v, max_elements, where);
        if (n > max_elements - total)
            throw MatError(where + ": its fields declare more elements than this file can hold");
        total += n;
        if (!it.v->data) continue;
        std::size_t children = 0;
        if (it.v->class_type == MAT_C_STRUCT) {
            const unsigned nf = Mat_VarGetNumberOfFields(const_cast<matvar_t*>(it.v));
            if (nf != 0 && n > max_elements / nf)
                throw MatError(where + ": struct fields too many for this file");
            children = n * nf;
        } else if (it.v->class_type == MAT_C_CELL) {
            children = n;
        } else {
            continue;
        }
        if (children > max_elements - total)
            throw MatError(where + ": its fields declare more elements than this file can hold");
        if (it.v->nbytes < children * sizeof(matvar_t*)) continue;  // matio keeps what it read
        const auto* kids = static_cast<matvar_t* const*>(it.v->data);
        for (std::size_t i = 0; i < children; ++i)
            todo.push_back({kids[i], it.depth + 1});
    }
    return total;
}

bool is_numeric(const matvar_t* v) noexcept {
    if (!v) return false;
    switch (v->class_type) {
        case MAT_C_DOUBLE:
        case MAT_C_SINGLE:
        case MAT_C_INT8:
        case MAT_C_UINT8:
        case MAT_C_INT16:
        case MAT_C_UINT16:
        case MAT_C_INT32:
        case MAT_C_UINT32:
        case MAT_C_INT64:
        case MAT_C_UINT64:
            return !v->isComplex;
        default:
            return false;
    }
}

namespace {
template <typename T>
void copy_as(const void* src, std::size_t n, std::vector<double>& out) {
    out.resize(n);
    const auto* p = static_cast<const unsigned char*>(src);
    for (std::size_t i = 0; i < n; ++i) {
        T v;
        std::memcpy(&v, p + i * sizeof(T), sizeof(T));
        out[i] = static_cast<double>(v);
    }
}
}  // namespace

std::vector<double> to_doubles(const matvar_t* v, const std::string& where) {
    if (!is_numeric(v)) throw MatError(where + ": not a real numeric array");
    const std::size_t n = element_count(v, std::size_t{1} << 31, where);
    std::vector<double> out;
    if (n == 0) return out;
    if (!v->data) throw MatError(where + ": no data (the variable could not be read)");
    std::size_t elem = 0;
    switch (v->class_type) {
        case MAT_C_DOUBLE:
            elem = sizeof(double);
            break;
        case MAT_C_SINGLE:
            elem = sizeof(float);
            break;
        case MAT_C_INT8:
        case MAT_C_UINT8:
            elem = 1;
            break;
        case MAT_C_INT16:
        case MAT_C_UINT16:
            elem = 2;
            break;
        case MAT_C_INT32:
        case MAT_C_UINT32:
            elem = 4;
            break;
        default:
            elem = 8;
            break;
    }
    if (v->nbytes < n * elem ||
        (v->data_size > 0 && static_cast<std::size_t>(v->data_size) != elem))
        throw MatError(where + ": data shorter than its dimensions (" + std::to_string(v->nbytes) +
                       " bytes for " + std::to_string(n) + " elements)");
    switch (v->class_type) {
        case MAT_C_DOUBLE:
            copy_as<double>(v->data, n, out);
            break;
        case MAT_C_SINGLE:
            copy_as<float>(v->data, n, out);
            break;
        case MAT_C_INT8:
            copy_as<std::int8_t>(v->data, n, out);
            break;
        case MAT_C_UINT8:
            copy_as<std::uint8_t>(v->data, n, out);
            break;
        case MAT_C_INT16:
            copy_as<std::int16_t>(v->data, n, out);
            break;
        case MAT_C_UINT16:
            copy_as<std::uint16_t>(v->data, n, out);
            break;
        case MAT_C_INT32:
            copy_as<std::int32_t>(v->data, n, out);
            break;
        case MAT_C_UINT32:
            copy_as<std::uint32_t>(v->data, n, out);
            break;
        case MAT_C_INT64:
            copy_as<std::int64_t>(v->data, n, out);
            break;
        case MAT_C_UINT64:
            copy_as<std::uint64_t>(v->data, n, out);
            break;
        default:
            break;
    }
    return out;
}

std::string to_string(const matvar_t* v) {
    if (!v || v->class_type != MAT_C_CHAR || !v->data) return {};
    std::size_t n = 0;
    try {
        n = element_count(v, std::size_t{1} << 24, "string");
    } catch (const MatError&) {
        return {};
    }
    if (v->data_size == 1 || v->data_type == MAT_T_UTF8 || v->data_type == MAT_T_UINT8 ||
        v->data_type == MAT_T_INT8) {
        n = std::min(n, v->nbytes);
        return std::string(static_cast<const char*>(v->data), n);
    }
    // UTF-16 (MATLAB's own char): keep ASCII, replace the rest by '?'.
    std::string s;
    const std::size_t width = v->data_size > 0 ? static_cast<std::size_t>(v->data_size) : 2;
    n = std::min(n, v->nbytes / width);
    const auto* p = static_cast<const unsigned char*>(v->data);
    for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t c = 0;
        std::memcpy(&c, p + i * width, std::min<std::size_t>(width, 4));
        s += c < 128 ? static_cast<char>(c) : '?';
    }
    return s;
}

}  // namespace imuwb::matlab::detail
