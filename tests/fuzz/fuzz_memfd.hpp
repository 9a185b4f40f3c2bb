#pragma once
// A fuzz input as a file in memory (memfd_create), for the targets whose loaders take a path:
// path() is /proc/self/fd/N while the object lives; ok() is false where no such file could be
// made or written whole (the target then skips the file part).
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace imuwb::fuzz {

class MemFile {
  public:
    MemFile(const std::uint8_t* data, std::size_t size, const char* name)
        : fd_(::memfd_create(name, MFD_CLOEXEC)) {
        if (fd_ < 0) return;
        std::size_t done = 0;
        while (done < size) {
            const ssize_t n = ::write(fd_, data + done, size - done);
            if (n <= 0) return;
            done += static_cast<std::size_t>(n);
        }
        path_ = "/proc/self/fd/" + std::to_string(fd_);
    }
    MemFile(const MemFile&) = delete;
    MemFile& operator=(const MemFile&) = delete;
    ~MemFile() {
        if (fd_ >= 0) ::close(fd_);
    }
    bool ok() const noexcept { return !path_.empty(); }
    const std::string& path() const noexcept { return path_; }

  private:
    int fd_ = -1;
    std::string path_;
};

}  // namespace imuwb::fuzz
