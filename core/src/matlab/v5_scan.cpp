// How many arrays a v5 MAT-file element declares, from its headers alone (v5_scan.hpp).
#include "matlab/v5_scan.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <vector>

#include "imuwb/matlab/mat_file.hpp"

namespace imuwb::matlab::detail {
namespace {

constexpr std::uint32_t kMiMatrix = 14;
constexpr std::uint32_t kMiCompressed = 15;
constexpr std::uint32_t kCell = 1, kStruct = 2, kObject = 3;  // mxCELL_CLASS, mxSTRUCT_CLASS, ...
constexpr int kMaxDepth = 32;

std::uint32_t word32(const unsigned char* p, bool swap) {
    if (swap)
        return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 |
               p[3];
    return std::uint32_t{p[3]} << 24 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[1]} << 8 | p[0];
}

// Bytes of the element's content: the file's own, or inflated from them (miCOMPRESSED).
class Source {
  public:
    Source(std::istream& in, std::uint64_t offset, std::uint64_t nbytes, bool compressed)
        : in_(in), left_(nbytes), compressed_(compressed) {
        in_.clear();
        in_.seekg(static_cast<std::streamoff>(offset));
        if (compressed_) ok_ = inflateInit(&z_) == Z_OK;
    }
    ~Source() {
        if (compressed_ && ok_) inflateEnd(&z_);
    }
    Source(const Source&) = delete;
    Source& operator=(const Source&) = delete;

    std::uint64_t pos() const noexcept { return pos_; }

    // Exactly n bytes into p (p may be null: skipped); false at the end or on an error.
    bool take(unsigned char* p, std::uint64_t n) {
        while (n > 0) {
            if (out_at_ == out_.size() && !refill()) return false;
            const auto k =
                static_cast<std::size_t>(std::min<std::uint64_t>(n, out_.size() - out_at_));
            if (p) {
                std::memcpy(p, out_.data() + out_at_, k);
                p += k;
            }
            out_at_ += k;
            pos_ += k;
            n -= k;
        }
        return true;
    }

  private:
    bool refill() {
        out_.clear();
        out_at_ = 0;
        if (!ok_) return false;
        if (!compressed_) {
            if (left_ == 0) return false;
            out_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(left_, kChunk)));
            in_.read(reinterpret_cast<char*>(out_.data()),
                     static_cast<std::streamsize>(out_.size()));
            out_.resize(static_cast<std::size_t>(in_.gcount()));
            left_ -= out_.size();
            return !out_.empty();
        }
        out_.resize(kChunk);
        z_.next_out = out_.data();
        z_.avail_out = static_cast<uInt>(out_.size());
        while (z_.avail_out == out_.size() && !ended_) {
            if (z_.avail_in == 0) {
                if (left_ == 0) break;
                in_buf_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(left_, kChunk)));
                in_.read(reinterpret_cast<char*>(in_buf_.data()),
                         static_cast<std::streamsize>(in_buf_.size()));
                in_buf_.resize(static_cast<std::size_t>(in_.gcount()));
                if (in_buf_.empty()) break;
                left_ -= in_buf_.size();
                z_.next_in = in_buf_.data();
                z_.avail_in = static_cast<uInt>(in_buf_.size());
            }
            const int rc = inflate(&z_, Z_NO_FLUSH);
            if (rc == Z_STREAM_END)
                ended_ = true;
            else if (rc != Z_OK)
                break;  // corrupt stream: matio will say so
        }
        out_.resize(out_.size() - z_.avail_out);
        return !out_.empty();
    }

    static constexpr std::size_t kChunk = 1 << 16;
    std::istream& in_;
    std::uint64_t left_;
    bool compressed_;
    bool ok_ = true;
    bool ended_ = false;
    z_stream z_{};
    std::vector<unsigned char> in_buf_, out_;
    std::size_t out_at_ = 0;
    std::uint64_t pos_ = 0;
};

// Walks miMATRIX headers, skipping data. Stops quietly at anything malformed (matio then names
// the problem); throws only when the declared arrays pass the limit.
class Walker {
  public:
    Walker(Source& s, bool swap, std::uint64_t max_arrays, const std::string& where)
        : s_(s), swap_(swap), max_(max_arrays), where_(where) {}

    std::uint64_t arrays() const noexcept { return count_; }

    // One element tag: type and size, and for the small format its (at most 4) data bytes.
    bool tag(std::uint32_t& type, std::uint32_t& n, bool& small, unsigned char data[4]) {
        unsigned char t[8];
        if (!s_.take(t, 8)) return false;
        const std::uint32_t w = word32(t, swap_);
        small = (w >> 16) != 0;
        if (small) {  // a size over 4 is malformed; matio reads on regardless, and so does this
            type = w & 0xFFFFu;
            n = std::min<std::uint32_t>(w >> 16, 4);
            std::memcpy(data, t + 4, 4);
            return true;
        }
        type = w;
        n = word32(t + 4, swap_);
        return true;
    }
    bool skip_data(std::uint32_t n) { return s_.take(nullptr, (std::uint64_t{n} + 7) / 8 * 8); }
    // The rest of an element of `n` data bytes (padded to 8) after `done` of them were read.
    bool skip_data_after(std::uint32_t n, std::uint32_t done) {
        return s_.take(nullptr, (std::uint64_t{n} + 7) / 8 * 8 - done);
    }

    // The content of one miMATRIX element of `nbytes`.
    bool matrix(std::uint32_t nbytes, int depth) {
        if (nbytes == 0) return true;  // an empty array
        if (depth > kMaxDepth) return false;
        const std::uint64_t start = s_.pos();
        add(1);
        std::uint32_t type = 0, n = 0;
        bool small = false;
        unsigned char sd[4];
        unsigned char flags[8];
        // Types are not checked (matio does not check them all either): sizes decide the walk.
        if (!tag(type, n, small, sd)) return false;
        if (small)
            std::memcpy(flags, sd, 4);
        else if (n < 4 || !s_.take(flags, 4) || !skip_data_after(n, 4))
            return false;
        const std::uint32_t cls = word32(flags, swap_) & 0xFFu;
        // Dimensions (int32, at most 64 of them).
        if (!tag(type, n, small, sd) || n > 256) return false;
        n -= n % 4;
        std::array<unsigned char, 256> dims{};
        if (small)
            std::memcpy(dims.data(), sd, n);
        else if (!s_.take(dims.data(), n) || !s_.take(nullptr, (8 - n % 8) % 8))
            return false;  // (n is a multiple of 4 here, the element's own size may not be)
        std::uint64_t elems = 1;
        for (std::uint32_t i = 0; i < n; i += 4) {
            const auto d = static_cast<std::int32_t>(word32(dims.data() + i, swap_));
            if (d < 0) return false;
            elems = saturating_mul(elems, static_cast<std::uint64_t>(d));
        }
        // The array's name.
        if (!tag(type, n, small, sd) || (!small && !skip_data(n))) return false;
        std::uint64_t children = 0;
        if (cls == kStruct || cls == kObject) {
            if (cls == kObject && (!tag(type, n, small, sd) || (!small && !skip_data(n))))
                return false;
            std::uint32_t fnlen = 0;
            if (!tag(type, n, small, sd)) return false;
            if (small) {
                fnlen = word32(sd, swap_);
            } else {
                unsigned char v[4];
                if (n < 4 || !s_.take(v, 4) || !skip_data_after(n, 4)) return false;
                fnlen = word32(v, swap_);
            }
            if (!tag(type, n, small, sd) || fnlen == 0) return false;
            // Counted as declared, before the names are there to read: matio allocates by the
            // declared size too.
            children = saturating_mul(elems, n / fnlen);
            add(children);
            if (!small && !skip_data(n)) return false;
        } else if (cls == kCell) {
            children = elems;
            add(children);  // matio makes one matvar_t for each before any is read
        }
        for (std::uint64_t k = 0; k < children; ++k) {
            if (!tag(type, n, small, sd) || small || type != kMiMatrix) return false;
            if (!matrix(n, depth + 1)) return false;
            --count_;  // counted above with its parent
        }
        const std::uint64_t used = s_.pos() - start;
        if (used > nbytes) return false;
        return s_.take(nullptr, nbytes - used);
    }

  private:
    static std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b) {
        if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a)
            return std::numeric_limits<std::uint64_t>::max();
        return a * b;
    }
    void add(std::uint64_t k) {
        count_ = k > max_ - std::min(count_, max_) ? max_ + 1 : count_ + k;
        if (count_ > max_)
            throw MatError(where_ + " declares more than " + std::to_string(max_) +
                           " arrays (struct fields and cell elements counted): refused before "
                           "reading, as no IMU recording is laid out so");
    }

    Source& s_;
    bool swap_;
    std::uint64_t max_;
    std::string where_;
    std::uint64_t count_ = 0;
};

}  // namespace

std::uint64_t v5_declared_arrays(std::istream& in, std::uint64_t offset, std::uint32_t type,
                                 std::uint32_t nbytes, bool swap, std::uint64_t max_arrays,
                                 const std::string& where) {
    Source src(in, offset + 8, nbytes, type == kMiCompressed);
    Walker w(src, swap, max_arrays, where);
    std::uint32_t t = kMiMatrix, n = nbytes;
    bool small = false;
    unsigned char sd[4];
    if (type == kMiCompressed && (!w.tag(t, n, small, sd) || small || t != kMiMatrix))
        return w.arrays();
    w.matrix(n, 0);
    return w.arrays();
}

}  // namespace imuwb::matlab::detail
