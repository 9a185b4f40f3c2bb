#include "file_util.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace imuwb::session::detail {

BlockFile::~BlockFile() {
    if (fd_ >= 0) ::close(fd_);
}

bool BlockFile::open(const std::filesystem::path& path, std::string& error) {
    path_ = path.string();
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) {
        error = path_ + ": cannot open: " + std::strerror(errno);
        return false;
    }
    struct stat st {};
    if (::fstat(fd_, &st) == 0) {
        if (S_ISDIR(st.st_mode)) {
            error = path_ + ": is a directory";
            return false;
        }
        if (st.st_size > 0) size_ = static_cast<std::uint64_t>(st.st_size);
        regular_ = S_ISREG(st.st_mode);
    }
    ::posix_fadvise(fd_, 0, 0, POSIX_FADV_SEQUENTIAL);
    return true;
}

long BlockFile::fill(char* buf, std::size_t n, std::uint64_t offset, bool positional,
                     std::string& error) const {
    std::size_t got = 0;
    while (got < n) {  // fill the block (pipes and FIFOs return short reads)
        const ssize_t r = positional
                              ? ::pread(fd_, buf + got, n - got, static_cast<off_t>(offset + got))
                              : ::read(fd_, buf + got, n - got);
        if (r < 0) {
            if (errno == EINTR) continue;
            error = path_ + ": read error at byte offset " + std::to_string(offset + got) + ": " +
                    std::strerror(errno);
            return -1;
        }
        if (r == 0) break;
        got += static_cast<std::size_t>(r);
    }
    return static_cast<long>(got);
}

long BlockFile::read(char* buf, std::size_t n, std::string& error) {
    const long got = fill(buf, n, offset_, false, error);
    if (got > 0) offset_ += static_cast<std::uint64_t>(got);
    return got;
}

long BlockFile::read_at(std::uint64_t offset, char* buf, std::size_t n, std::string& error) const {
    return fill(buf, n, offset, true, error);
}

}  // namespace imuwb::session::detail
