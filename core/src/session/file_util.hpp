#pragma once
// Private helper: a file read block by block (the streaming loaders).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace imuwb::session::detail {

// A file read front to back in blocks (the streaming loaders).
class BlockFile {
  public:
    BlockFile() = default;
    BlockFile(const BlockFile&) = delete;
    BlockFile& operator=(const BlockFile&) = delete;
    ~BlockFile();
    // False with "<path>: <reason>" in `error` (missing, unreadable, a directory).
    bool open(const std::filesystem::path& path, std::string& error);
    // Up to `n` bytes; 0 at the end; -1 with the path and byte offset in `error`.
    long read(char* buf, std::size_t n, std::string& error);
    // Up to `n` bytes at `offset` (pread: any thread, any order; a regular file only).
    long read_at(std::uint64_t offset, char* buf, std::size_t n, std::string& error) const;
    std::uint64_t size() const noexcept { return size_; }
    // A regular file (read_at works); not a pipe, FIFO or character device.
    bool seekable() const noexcept { return regular_; }

  private:
    // Up to `n` bytes, by read() or by pread() at `offset`; errors name `offset`.
    long fill(char* buf, std::size_t n, std::uint64_t offset, bool positional,
              std::string& error) const;

    int fd_ = -1;
    std::string path_;
    std::uint64_t size_ = 0, offset_ = 0;
    bool regular_ = false;
};

}  // namespace imuwb::session::detail
