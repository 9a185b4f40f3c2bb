// The CSV row reader (csv_rows.hpp).
#include "csv_rows.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

#include "csv_tokenize.hpp"
#include "imuwb/common/huge_pages.hpp"
#include "imuwb/protocol/number.hpp"

namespace imuwb::session::csvdetail {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kMaxColumns = 4096;
}  // namespace

bool parse_cell(std::string_view cell, double& v) {
    if (cell.empty()) {
        v = kNaN;
        return true;
    }
    const auto st = protocol::parse_double(cell, v);
    if (st == protocol::NumberStatus::Ok) return true;
    if (st == protocol::NumberStatus::NotFinite) {
        v = kNaN;
        return true;
    }
    return false;
}

bool is_raw_line(std::string_view cell) {
    while (!cell.empty() && (cell.front() == '\r' || cell.front() == '\n' || cell.front() == ' '))
        cell.remove_prefix(1);
    return cell.starts_with("$VN");
}

RowReader::RowReader(std::string source, const CsvOptions& options, LoadReport& report)
    : source_(std::move(source)), opt_(options), report_(report) {}

RowReader::RowReader(const RowReader& head, LoadReport& report)
    : source_(head.source_),
      opt_(head.opt_),
      report_(report),
      started_(head.started_),
      delim_(head.delim_),
      header_(head.header_),
      raw_col_(head.raw_col_),
      fast_(head.fast_) {
    cols_.reserve(head.cols_.size());
    for (const auto& c : head.cols_) {
        Column k;
        k.file_name = c.file_name;
        k.channel = c.channel;
        k.numeric = c.numeric;
        cols_.push_back(std::move(k));
    }
    // The part's first rows must not settle the column kinds again.
    settled_ = head.settled_;
    row_.resize(cols_.size());
}

void RowReader::absorb(RowReader&& part, LoadReport& part_report) {
    for (std::size_t c = 0; c < cols_.size(); ++c) {
        auto& v = cols_[c].values;
        const auto& w = part.cols_[c].values;
        v.insert(v.end(), w.begin(), w.end());
        std::vector<double>().swap(part.cols_[c].values);
    }
    raw_cells_.insert(raw_cells_.end(), std::make_move_iterator(part.raw_cells_.begin()),
                      std::make_move_iterator(part.raw_cells_.end()));
    rows_ += part.rows_;
    parts_ += part.parts_;
    report_.lines_total += part_report.lines_total;
    report_.lines_bad += part_report.lines_bad;
    // The part's problems in its order, under this reader's limit; those it held back count.
    for (auto& w : part_report.warnings)
        warn(std::move(w));
    listed_ += part.listed_ - std::min(part.listed_, kMaxListed);
}

const char* RowReader::fast_row(const char* p, const char* end) {
    const std::size_t ncol = cols_.size();
    const bool ws = delim_ == ' ';
    for (std::size_t c = 0; c < ncol; ++c) {
        const char* e = protocol::scan_decimal(p, end, row_[c]);
        if (!e || e == end) return nullptr;
        if (c + 1 < ncol) {
            if (ws ? (*e != ' ' && *e != '\t') : *e != delim_) return nullptr;
        } else {
            if (*e == '\r' && ++e == end) return nullptr;
            if (*e != '\n') return nullptr;
        }
        p = e + 1;
    }
    ++report_.lines_total;
    for (std::size_t c = 0; c < ncol; ++c)
        cols_[c].values.push_back(row_[c]);
    ++rows_;
    return p;
}

std::size_t RowReader::lines(std::string_view text, std::uint64_t& no, bool& ok) {
    ok = true;
    const char* const begin = text.data();
    const char* const end = begin + text.size();
    const char* p = begin;
    while (p < end) {
        if (fast_) {
            if (const char* q = fast_row(p, end)) {
                ++no;
                p = q;
                continue;
            }
        }
        const auto* nl =
            static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
        if (!nl) break;
        if (!line(std::string_view(p, static_cast<std::size_t>(nl - p)), ++no)) {
            ok = false;
            break;
        }
        p = nl + 1;
    }
    return static_cast<std::size_t>(p - begin);
}

std::string RowReader::at(std::uint64_t line) const {
    return source_ + ":" + std::to_string(line) + ": ";
}

void RowReader::reserve(std::size_t rows) {
    for (auto& c : cols_)
        if (c.numeric) {
            c.values.reserve(rows);
            advise_huge_pages(c.values.data(), c.values.capacity() * sizeof(double));
        }
    if (raw_col_ >= 0) raw_cells_.reserve(rows);
}

void RowReader::warn(std::string w) {
    if (listed_++ < kMaxListed) report_.warnings.push_back(std::move(w));
}

void RowReader::finish_warnings() {
    if (listed_ > kMaxListed)
        report_.warnings.push_back(source_ + ": " + std::to_string(listed_ - kMaxListed) +
                                   " more problem(s) not listed");
}

bool RowReader::line(std::string_view l, std::uint64_t no) {
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    std::string_view t = l;
    while (!t.empty() && (t.front() == ' ' || t.front() == '\t'))
        t.remove_prefix(1);
    if (t.empty() || t.front() == '#') return true;  // blank and comment lines
    if (l.find('\0') != std::string_view::npos) {
        warn(at(no) + "line holds NUL bytes: skipped (is this really a text file?)");
        ++report_.lines_bad;
        return true;
    }
    if (!started_) return first_line(l, no);
    data_line(l, no);
    return true;
}

bool RowReader::first_line(std::string_view l, std::uint64_t no) {
    started_ = true;
    delim_ = opt_.delimiter ? opt_.delimiter : detect_delimiter(l);
    split_fields(l, delim_, fields_, arena_);
    if (opt_.has_header) {
        header_ = *opt_.has_header;
    } else {
        for (const auto& f : fields_) {
            double v;
            if (!parse_cell(f, v) && !is_raw_line(f)) header_ = true;
        }
    }
    const std::size_t ncol = fields_.size();
    if (ncol == 0) {
        error_ = at(no) + "no columns found";
        return false;
    }
    if (ncol > kMaxColumns) {
        error_ = at(no) + "more than 4096 columns: not a sensor table";
        return false;
    }
    cols_.resize(ncol);
    for (std::size_t c = 0; c < ncol; ++c)
        cols_[c].file_name = header_ ? std::string(fields_[c]) : "col" + std::to_string(c + 1);
    if (!header_) data_line(l, no);
    return true;
}

void RowReader::data_line(std::string_view l, std::uint64_t no) {
    split_fields(l, delim_, fields_, arena_);
    ++report_.lines_total;
    const std::size_t ncol = cols_.size();
    if (fields_.size() != ncol) {
        ++report_.lines_bad;
        warn(at(no) + "expected " + std::to_string(ncol) + " fields, found " +
             std::to_string(fields_.size()) + ": row skipped");
        return;
    }
    if (!settled_) {  // the first good row decides which columns are numbers and which is raw
        settled_ = true;
        for (std::size_t c = 0; c < ncol; ++c) {
            double v;
            if (is_raw_line(fields_[c]) && raw_col_ < 0) {
                raw_col_ = static_cast<std::ptrdiff_t>(c);
                cols_[c].numeric = false;  // never a time or data column (fuzz regression)
            } else if (!parse_cell(fields_[c], v)) {
                cols_[c].numeric = false;
            }
        }
        fast_ = raw_col_ < 0 &&
                std::all_of(cols_.begin(), cols_.end(), [](const Column& k) { return k.numeric; });
        row_.resize(ncol);
    }
    std::size_t k = 0;
    for (std::size_t c = 0; c < ncol; ++c) {
        if (static_cast<std::ptrdiff_t>(c) == raw_col_ || !cols_[c].numeric) continue;
        double v;
        if (!parse_cell(fields_[c], v)) {
            warn(at(no) + "column '" + cols_[c].file_name + "': '" +
                 std::string(fields_[c].substr(0, 40)) + "' is not a number: row skipped");
            ++report_.lines_bad;
            return;
        }
        row_[k++] = v;
    }
    k = 0;
    for (std::size_t c = 0; c < ncol; ++c) {
        if (static_cast<std::ptrdiff_t>(c) == raw_col_)
            raw_cells_.emplace_back(fields_[c]);
        else if (cols_[c].numeric)
            cols_[c].values.push_back(row_[k++]);
    }
    ++rows_;
}

}  // namespace imuwb::session::csvdetail
