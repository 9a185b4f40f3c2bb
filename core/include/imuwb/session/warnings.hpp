#pragma once
// Loader warnings as a person reads them: warnings that differ only in their numbers (a line,
// a byte offset, a message index, a time) are one kind; each kind shows its first few and then
// how many more there were. One home for the GUI's Session panel, `imuwb info` and the report.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace imuwb::session {

// The kind of a warning: its text with every run of digits as '#' ("f.bag: message 12 at
// 3.5 s" -> "f.bag: message # at #.# s").
std::string warning_kind(std::string_view warning);

// The warnings grouped by kind in the order each kind first appears; of each kind the first
// `keep` are listed and then one line "... and N more like the one above". Nothing is lost from
// a kind of at most `keep` + 1 (the last one is listed rather than counted).
std::vector<std::string> collapse_warnings(const std::vector<std::string>& warnings,
                                           std::size_t keep = 3);

}  // namespace imuwb::session
