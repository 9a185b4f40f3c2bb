#pragma once
// Private to the CSV importer: the row reader. It takes the file one physical line at a time (so
// a file is never held in memory whole), settles the delimiter and header on the first data
// line, and keeps one vector of numbers per numeric column plus the raw `$VN...` cells.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "imuwb/session/csv.hpp"

namespace imuwb::session::csvdetail {

struct Column {
    std::string file_name;
    std::string channel;  // "" = Other under its own name, "-" = dropped
    std::vector<double> values;
    bool numeric = true;
};

// At most this many problems are listed one by one; the rest are counted.
inline constexpr std::size_t kMaxListed = 20;

bool parse_cell(std::string_view cell, double& v);
bool is_raw_line(std::string_view cell);

class RowReader {
  public:
    RowReader(std::string source, const CsvOptions& options, LoadReport& report);
    // A reader for a later part of the same file, settled as `head` is (delimiter, header,
    // columns and their kinds) with none of its rows; it reports into `report`.
    RowReader(const RowReader& head, LoadReport& report);

    // One physical line without its '\n' (a trailing '\r' is dropped), numbered from 1.
    // Returns false on a fatal error (then error() says what, naming the file and line).
    bool line(std::string_view l, std::uint64_t no);

    // Every complete line of `text` (each ended by '\n'), numbered on from `no` (advanced).
    // Rows of plain numbers take a fast path (the same values as line()); everything else goes
    // through line(). Returns the bytes used, up to and including the last '\n'; `ok` is false
    // on a fatal error (error()).
    std::size_t lines(std::string_view text, std::uint64_t& no, bool& ok);

    // Appends the rows, counts and problems of `part` (a later part of the file, read by the
    // second constructor into `part_report`), as if this reader had read them itself.
    void absorb(RowReader&& part, LoadReport& part_report);

    // Capacity for about `rows` rows in every column read so far (the streaming loader's
    // estimate from the file size), so that the columns do not grow by doubling.
    void reserve(std::size_t rows);

    // A warning, counted against kMaxListed.
    void warn(std::string w);
    // Appends "N more problem(s) not listed" when some were held back.
    void finish_warnings();

    const std::string& error() const noexcept { return error_; }
    bool started() const noexcept { return started_; }
    char delimiter() const noexcept { return delim_; }
    bool header() const noexcept { return header_; }
    std::uint64_t rows() const noexcept { return rows_; }
    // Parts of the file read at once by their own readers (1, or more after absorb()).
    unsigned parts() const noexcept { return parts_; }
    std::ptrdiff_t raw_column() const noexcept { return raw_col_; }
    std::vector<Column>& columns() noexcept { return cols_; }
    std::vector<std::string>& raw_cells() noexcept { return raw_cells_; }
    std::string at(std::uint64_t line) const;

  private:
    bool first_line(std::string_view l, std::uint64_t no);
    void data_line(std::string_view l, std::uint64_t no);
    // One line of `ncol` plain numbers at p, ended by '\n' (or "\r\n"): appended, and the
    // position after it returned; nullptr (nothing changed) for anything else.
    const char* fast_row(const char* p, const char* end);

    std::string source_;
    const CsvOptions& opt_;
    LoadReport& report_;
    std::string error_;
    std::size_t listed_ = 0;
    bool started_ = false;
    char delim_ = ',';
    bool header_ = false;
    std::vector<Column> cols_;
    std::vector<std::string> raw_cells_;
    std::ptrdiff_t raw_col_ = -1;
    std::uint64_t rows_ = 0;
    unsigned parts_ = 1;
    bool settled_ = false;  // the column kinds are decided (by the first good row)
    bool fast_ = false;     // every column numeric, no raw column: fast_row() applies
    std::vector<std::string_view> fields_;  // the current line's fields (csv_tokenize.hpp)
    std::string arena_;
    std::vector<double> row_;
};

// Everything after the rows are read (csv_import.cpp): channel mapping, the time column and its
// unit, unit checks of the mapped columns, the raw column, and the session.
LoadResult build_session(RowReader& rr, const std::string& source, const CsvOptions& opt,
                         LoadReport& report);

}  // namespace imuwb::session::csvdetail
