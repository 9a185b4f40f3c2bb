// SessionBuilder's spill files (builder.hpp, spill_above): columns of a session too large for
// memory written to unnamed files as rows come, and mapped back when the session is finished.
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "imuwb/session/builder.hpp"

namespace imuwb::session {

namespace {

[[noreturn]] void fail(const std::filesystem::path& dir, const char* what) {
    throw std::runtime_error("spilling the session's columns to " + dir.string() + ": " + what +
                             ": " + std::strerror(errno));
}

void write_all(int fd, const void* data, std::size_t n, const std::filesystem::path& dir) {
    const auto* p = static_cast<const char*>(data);
    while (n > 0) {
        const ssize_t w = ::write(fd, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) fail(dir, "write");
        p += w;
        n -= static_cast<std::size_t>(w);
    }
}

// An unnamed file in `dir` (O_TMPFILE), or one unlinked at once where the file system has none.
int unnamed_file(const std::filesystem::path& dir) {
    int fd = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
    if (fd >= 0) return fd;
    std::string name = (dir / "imuwb-columns-XXXXXX").string();
    fd = ::mkostemp(name.data(), O_CLOEXEC);
    if (fd < 0) fail(dir, "cannot make a file");
    ::unlink(name.c_str());
    return fd;
}

}  // namespace

SessionBuilder::SpillFile& SessionBuilder::SpillFile::operator=(SpillFile&& o) noexcept {
    if (this != &o) {
        if (fd >= 0) ::close(fd);
        fd = o.fd;
        o.fd = -1;
    }
    return *this;
}

SessionBuilder::SpillFile::~SpillFile() {
    if (fd >= 0) ::close(fd);
}

void SessionBuilder::spill_above(std::size_t bytes, std::filesystem::path dir) {
    spill_bytes_ = bytes;
    spill_dir_ = std::move(dir);
}

std::size_t SessionBuilder::memory_bytes() const noexcept {
    std::size_t n = 0;
    for (const auto& c : channels_)
        n += c.values.bytes();
    return n;
}

void SessionBuilder::open_spill(std::size_t col) {
    if (spill_.size() <= col) spill_.resize(col + 1);
    SpillFile& f = spill_[col];
    if (f.fd >= 0) return;
    f = SpillFile(unnamed_file(spill_dir_));
    // The rows already spilled lack this channel.
    const Column& v = channels_[col].values;
    constexpr std::size_t kBlock = 16384;
    const std::vector<double> nan_d(v.is_f32() ? 0 : kBlock,
                                    std::numeric_limits<double>::quiet_NaN());
    const std::vector<float> nan_f(v.is_f32() ? kBlock : 0,
                                   std::numeric_limits<float>::quiet_NaN());
    for (std::size_t done = 0; done < spilled_rows_;) {
        const std::size_t n = std::min(kBlock, spilled_rows_ - done);
        if (v.is_f32())
            write_all(f.fd, nan_f.data(), n * sizeof(float), spill_dir_);
        else
            write_all(f.fd, nan_d.data(), n * sizeof(double), spill_dir_);
        done += n;
    }
}

void SessionBuilder::spill_rows() {
    const std::size_t rows = memory_rows();
    for (std::size_t c = 0; c < channels_.size(); ++c) {
        open_spill(c);
        Column& v = channels_[c].values;
        const auto f = v.f32();
        const auto d = v.f64();
        if (v.is_f32())
            write_all(spill_[c].fd, f.data(), f.size_bytes(), spill_dir_);
        else
            write_all(spill_[c].fd, d.data(), d.size_bytes(), spill_dir_);
        v.clear();  // keeps its memory for the next rows
    }
    spilled_rows_ += rows;
}

void SessionBuilder::map_spilled() {
    for (std::size_t c = 0; c < channels_.size(); ++c) {
        Channel& ch = channels_[c];
        const Column::Storage storage = ch.values.storage();
        const std::size_t bytes = spilled_rows_ * ch.values.element_size();
        std::shared_ptr<const ColumnMapping> map;
        if (bytes > 0) {
            void* p = ::mmap(nullptr, bytes, PROT_READ, MAP_SHARED, spill_[c].fd, 0);
            if (p == MAP_FAILED) fail(spill_dir_, "mmap");
            ::madvise(p, bytes, MADV_SEQUENTIAL);  // the kernels read a column front to back
            map = std::make_shared<const ColumnMapping>(p, bytes);
        }
        ch.values = Column::mapped(std::move(map), storage, spilled_rows_);
    }
    spill_.clear();  // the mappings keep the files
}

}  // namespace imuwb::session
