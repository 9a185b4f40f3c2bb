#pragma once
// The parameter table written as CSV, JSON, Markdown or LaTeX (exactly the values shown).
#include <string>

#include "parameter_data.hpp"

namespace imuwb::ui {

enum class TableFormat { Csv, Json, Markdown, Latex };

// By extension: .csv, .json, .md, .tex; false when unknown.
bool table_format_from_extension(const std::string& path, TableFormat& out);
std::string format_table(const ParameterTableData& t, TableFormat f);
// Writes the file; returns "" or a message naming the file.
std::string write_table(const ParameterTableData& t, const std::string& path, TableFormat f);

}  // namespace imuwb::ui
