#pragma once
// Helpers of the report tests: a QGuiApplication on the offscreen platform, running poppler's
// pdftotext / pdfimages, and the numbers of an analysis formatted as the report prints them.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <QGuiApplication>
#include <nlohmann/json.hpp>

#include "run_command.hpp"

namespace imuwb::test {

inline void ensure_gui_app() {
    if (QCoreApplication::instance()) return;
    if (std::getenv("QT_QPA_PLATFORM") == nullptr) setenv("QT_QPA_PLATFORM", "offscreen", 1);
    static int argc = 1;
    static char name[] = "render-test";
    static char* argv[] = {name, nullptr};
    static auto app = std::make_unique<QGuiApplication>(argc, argv);
}

// The text of a PDF (pdftotext -layout). Fails the test when pdftotext is missing or fails.
inline std::string pdf_text(const std::filesystem::path& pdf) {
    int code = -1;
    const std::string t = run_command("pdftotext -layout '" + pdf.string() + "' - 2>&1", &code);
    EXPECT_EQ(code, 0) << "pdftotext (poppler-utils, packaging/install-build-deps.sh) failed: "
                       << t;
    return t;
}

// Rows of `pdfimages -list` after its two header lines: the raster images in the PDF.
inline std::vector<std::string> pdf_images(const std::filesystem::path& pdf) {
    int code = -1;
    const std::string t = run_command("pdfimages -list '" + pdf.string() + "' 2>&1", &code);
    EXPECT_EQ(code, 0) << "pdfimages failed: " << t;
    std::vector<std::string> rows;
    std::size_t start = 0, line = 0;
    while (start < t.size()) {
        const auto end = t.find('\n', start);
        const std::string l = t.substr(start, end == std::string::npos ? end : end - start);
        if (line++ >= 2 && !l.empty()) rows.push_back(l);
        if (end == std::string::npos) break;
        start = end + 1;
    }
    return rows;
}

// The numbers of `imuwb analyze --json` that the report prints, formatted the same way
// (%.6g statistics, %.4g noise parameters, sigma_min and datasheet ratios), with a label for
// failure messages.
struct ExpectedNumber {
    std::string label, text;
};

inline std::string g(double v, int digits) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

inline std::vector<ExpectedNumber> report_numbers(const nlohmann::json& analyze) {
    std::vector<ExpectedNumber> out;
    for (const auto& c : analyze.at("channels")) {
        const std::string name = c.at("name");
        const auto& s = c.at("stats");
        out.push_back({name + " mean", g(s.at("mean").get<double>(), 6)});
        out.push_back({name + " stddev", g(s.at("stddev").get<double>(), 6)});
        out.push_back({name + " min", g(s.at("min").get<double>(), 6)});
        out.push_back({name + " max", g(s.at("max").get<double>(), 6)});
        if (c.contains("noise") && c["noise"].is_object() && c["noise"].contains("fit")) {
            for (const auto& [sym, t] : c["noise"]["fit"]["terms"].items())
                if (t.at("resolved").get<bool>() && t.at("value").is_number())
                    out.push_back({name + " fit " + sym, g(t["value"].get<double>(), 4)});
            if (c["noise"]["sigma_min"].is_number())
                out.push_back({name + " sigma_min", g(c["noise"]["sigma_min"].get<double>(), 4)});
        }
        if (c.contains("datasheet_comparison"))
            for (const auto& d : c["datasheet_comparison"])
                if (d.at("available").get<bool>() && d.at("ratio").is_number())
                    out.push_back({name + " ratio " + d.at("parameter").get<std::string>(),
                                   g(d["ratio"].get<double>(), 4)});
    }
    return out;
}

inline void expect_numbers_in(const std::string& text, const nlohmann::json& analyze) {
    const auto nums = report_numbers(analyze);
    ASSERT_GT(nums.size(), 20u);
    for (const auto& n : nums)
        EXPECT_NE(text.find(n.text), std::string::npos)
            << n.label << " = " << n.text << " is not in the report";
}

inline const std::vector<std::string>& report_sections() {
    static const std::vector<std::string> s = {"1. Session",
                                               "Data quality",
                                               "2. Statistics",
                                               "Tilt and field magnitude",
                                               "3. Time series and histograms",
                                               "4. Allan deviation",
                                               "5. Noise parameters",
                                               "6. Datasheet comparison",
                                               "7. Reading of the results",
                                               "8. Method"};
    return s;
}

}  // namespace imuwb::test
