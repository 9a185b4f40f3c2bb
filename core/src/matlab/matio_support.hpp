#pragma once
// matio plumbing shared by the reader and the writer (not installed).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <matio.h>

namespace imuwb::matlab::detail {

// Routes matio's messages into a per-thread buffer instead of stderr; taken() returns and clears
// them. Construct one around every use of matio, before the first matio object (so that it
// outlives them all): it also holds the process-wide matio lock for its lifetime. matio's log
// handler is one global, and Debian's HDF5 (behind v7.3 files) is built without thread safety, so
// two threads must never be inside matio at once; a batch reads MAT-files one at a time while
// the other formats go on in parallel.
class LogCapture {
  public:
    LogCapture();
    std::string taken();

  private:
    std::unique_lock<std::recursive_mutex> lock_;
};

struct VarDeleter {
    void operator()(matvar_t* v) const noexcept {
        if (v) Mat_VarFree(v);
    }
};
using VarPtr = std::unique_ptr<matvar_t, VarDeleter>;

struct FileDeleter {
    void operator()(mat_t* m) const noexcept {
        if (m) Mat_Close(m);
    }
};
using FilePtr = std::unique_ptr<mat_t, FileDeleter>;

enum class Kind { V5, V73 };

// Checks the 128-byte header and, for v5, that every top-level element lies inside the file,
// before matio sees it. Throws MatError ("<file>: truncated at byte 1234: ...").
Kind prevalidate(const std::filesystem::path& file, std::uintmax_t& size_out);

// Number of elements, or throws when the dimensions overflow or exceed `max_elements`.
std::size_t element_count(const matvar_t* v, std::size_t max_elements, const std::string& where);

// Elements of a variable and, for structs and cells, of everything inside it (as far as matio
// has read the tree: Mat_VarReadInfo reads the fields' headers), against one budget. Called
// before Mat_VarRead so that a hostile header never makes anyone allocate for it.
std::size_t tree_element_count(const matvar_t* v, std::size_t max_elements,
                               const std::string& where);

// A real numeric (or logical) variable as doubles. Throws MatError naming `where`.
std::vector<double> to_doubles(const matvar_t* v, const std::string& where);

// A char variable as a string ("" when it is not one).
std::string to_string(const matvar_t* v);

bool is_numeric(const matvar_t* v) noexcept;

}  // namespace imuwb::matlab::detail
