#pragma once
// Private helpers of the CSV importer: line splitting and field tokenizing.
#include <string>
#include <string_view>
#include <vector>

namespace imuwb::session::csvdetail {

// Splits one line into fields. delim ' ' means runs of spaces/tabs. Double quotes group a field
// ("" inside quotes is a literal quote). Fields are trimmed of surrounding spaces. The fields
// are views into `line`, or into `arena` for quoted ones; valid until the next call.
void split_fields(std::string_view line, char delim, std::vector<std::string_view>& out,
                  std::string& arena);

// The delimiter of a sample line: the most frequent of ',', '\t', ';' outside quotes, or ' '.
char detect_delimiter(std::string_view line);

// Lower-case ASCII copy.
std::string lower(std::string_view s);

}  // namespace imuwb::session::csvdetail
