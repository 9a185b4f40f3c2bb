#include "table_export.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "imuwb/noise/units.hpp"

namespace imuwb::ui {

namespace {

std::string full(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

std::string shown(const ParameterCell& c, bool latex) {
    if (!c.resolved) return latex ? "---" : "unresolved";
    // LaTeX: math, a power of ten rather than e-notation ("$1.2\\times10^{-5}$").
    const auto number = [latex](double v, int digits) {
        return latex ? noise::number_latex(v, digits) : noise::format_number(v, digits);
    };
    std::string s = number(c.value, 4);
    if (c.uncertainty > 0) {
        s += latex ? " $\\pm$ " : " ± ";
        s += number(c.uncertainty, 2);
    }
    if (!c.verdict.empty()) {
        s += " [";
        s += c.verdict;
        s += "]";
    }
    return s;
}

std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char ch : s) {
        if (ch == '"') out += '"';
        out += ch;
    }
    return out + "\"";
}

std::string latex_escape(const std::string& s) {
    std::string out;
    for (char ch : s) {
        switch (ch) {
            case '_':
            case '%':
            case '&':
            case '#':
            case '$':
                out += '\\';
                out += ch;
                break;
            case '^':
                out += "\\^{}";
                break;
            default:
                out += ch;
        }
    }
    return out;
}

std::string to_csv(const ParameterTableData& t) {
    std::ostringstream o;
    o << "sensor,term,unit,channel,value,uncertainty,method,resolved,verdict,ratio,datasheet\n";
    for (const auto& sec : t.sections)
        for (const auto& r : sec.rows)
            for (std::size_t i = 0; i < r.cells.size(); ++i) {
                const auto& c = r.cells[i];
                o << sec.sensor << ',' << r.key << ',' << csv_field(r.unit) << ',' << r.channels[i]
                  << ',' << (c.resolved ? full(c.value) : "") << ','
                  << (c.resolved ? full(c.uncertainty) : "") << ',' << csv_field(c.method) << ','
                  << (c.resolved ? "true" : "false") << ',' << c.verdict << ','
                  << (c.verdict.empty() ? "" : full(c.ratio)) << ',' << csv_field(r.spec) << '\n';
            }
    return o.str();
}

std::string to_json(const ParameterTableData& t) {
    nlohmann::json j;
    j["source"] = t.source;
    j["datasheet"] = t.datasheet;
    j["range_s"] = {t.t_begin, t.t_end};
    j["sensors"] = nlohmann::json::array();
    for (const auto& sec : t.sections) {
        nlohmann::json s;
        s["sensor"] = sec.sensor;
        for (const auto& r : sec.rows) {
            nlohmann::json row;
            row["term"] = r.key;
            row["label"] = r.label;
            row["unit"] = r.unit;
            row["datasheet"] = r.spec;
            for (std::size_t i = 0; i < r.cells.size(); ++i) {
                const auto& c = r.cells[i];
                nlohmann::json cell;
                cell["resolved"] = c.resolved;
                cell["value"] = c.resolved ? nlohmann::json(c.value) : nlohmann::json(nullptr);
                cell["uncertainty"] =
                    c.resolved ? nlohmann::json(c.uncertainty) : nlohmann::json(nullptr);
                cell["method"] = c.method;
                if (!c.reason.empty()) cell["reason"] = c.reason;
                if (!c.verdict.empty()) {
                    cell["verdict"] = c.verdict;
                    cell["ratio"] = c.ratio;
                }
                row["axes"][r.channels[i]] = cell;
            }
            s["rows"].push_back(row);
        }
        j["sensors"].push_back(s);
    }
    return j.dump(2) + "\n";
}

std::string to_markdown(const ParameterTableData& t) {
    std::ostringstream o;
    o << "Noise parameters of " << t.source << " (" << noise::format_number(t.t_begin, 6) << " to "
      << noise::format_number(t.t_end, 6) << " s" << (t.datasheet.empty() ? "" : ", datasheet ")
      << t.datasheet << ")\n\n";
    for (const auto& sec : t.sections) {
        if (sec.rows.empty()) continue;
        o << "### " << sec.sensor << "\n\n| term | unit |";
        for (const auto& ch : sec.rows.front().channels)
            o << ' ' << ch << " |";
        o << " datasheet |\n|---|---|";
        for (std::size_t i = 0; i < sec.rows.front().channels.size(); ++i)
            o << "---|";
        o << "---|\n";
        for (const auto& r : sec.rows) {
            o << "| " << r.label << " | " << noise::unit_display(r.unit) << " |";
            for (const auto& c : r.cells)
                o << ' ' << shown(c, false) << " |";
            o << ' ' << (r.spec.empty() ? "-" : r.spec) << " |\n";
        }
        o << '\n';
    }
    return o.str();
}

std::string to_latex(const ParameterTableData& t) {
    std::ostringstream o;
    o << "% Noise parameters of " << t.source << "\n";
    for (const auto& sec : t.sections) {
        if (sec.rows.empty()) continue;
        const std::size_t n = sec.rows.front().channels.size();
        o << "\\begin{table}[h]\n\\centering\n\\caption{" << latex_escape(sec.sensor)
          << " noise parameters}\n\\begin{tabular}{ll" << std::string(n, 'r') << "l}\n\\hline\n"
          << "term & unit";
        for (const auto& ch : sec.rows.front().channels)
            o << " & " << latex_escape(ch);
        o << " & datasheet \\\\\n\\hline\n";
        for (const auto& r : sec.rows) {
            o << latex_escape(r.label) << " & " << noise::unit_latex(r.unit);
            for (const auto& c : r.cells)
                o << " & " << shown(c, true);
            o << " & " << (r.spec.empty() ? "---" : latex_escape(r.spec)) << " \\\\\n";
        }
        o << "\\hline\n\\end{tabular}\n\\end{table}\n\n";
    }
    return o.str();
}

}  // namespace

bool table_format_from_extension(const std::string& path, TableFormat& out) {
    const auto dot = path.rfind('.');
    if (dot == std::string::npos) return false;
    const std::string ext = path.substr(dot + 1);
    if (ext == "csv")
        out = TableFormat::Csv;
    else if (ext == "json")
        out = TableFormat::Json;
    else if (ext == "md")
        out = TableFormat::Markdown;
    else if (ext == "tex")
        out = TableFormat::Latex;
    else
        return false;
    return true;
}

std::string format_table(const ParameterTableData& t, TableFormat f) {
    switch (f) {
        case TableFormat::Csv:
            return to_csv(t);
        case TableFormat::Json:
            return to_json(t);
        case TableFormat::Markdown:
            return to_markdown(t);
        case TableFormat::Latex:
            return to_latex(t);
    }
    return {};
}

std::string write_table(const ParameterTableData& t, const std::string& path, TableFormat f) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) return path + ": cannot be written";
    out << format_table(t, f);
    out.close();
    if (!out) return path + ": write failed";
    return {};
}

}  // namespace imuwb::ui
