#pragma once
// How many arrays a v5 MAT-file element declares, read from its headers before matio sees the
// file (private to imuwb_matlab).
//
// While it lists the variables, matio allocates one matvar_t for every struct field and cell
// element a header declares, before any data is read: a 64 KiB compressed file that declares
// millions of struct elements made it allocate gigabytes (found by fuzz_matlab_read). The scan
// walks the miMATRIX headers (inflating miCOMPRESSED elements as a stream, skipping all data) and
// counts; the reader refuses the file when the count passes its limit.
#include <cstdint>
#include <istream>
#include <string>

namespace imuwb::matlab::detail {

// The arrays (the matrix itself, and every struct field and cell element inside it, at any depth)
// declared by the top-level element at byte `offset` of type miMATRIX (14) or miCOMPRESSED (15)
// and `nbytes` content bytes. Malformed headers end the walk quietly (matio reports them).
// Throws MatError, naming `where`, once the count passes `max_arrays`.
std::uint64_t v5_declared_arrays(std::istream& in, std::uint64_t offset, std::uint32_t type,
                                 std::uint32_t nbytes, bool swap, std::uint64_t max_arrays,
                                 const std::string& where);

}  // namespace imuwb::matlab::detail
