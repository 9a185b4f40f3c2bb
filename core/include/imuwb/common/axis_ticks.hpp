#pragma once
// Axis ticks and labels, one home for the rules the workstation's charts and the report's plots
// both follow (they had two looks: 83.0 / 165.9 / 248.9 s on screen, round numbers on paper):
//  - linear axes: steps of 1, 2 or 5 x 10^k, labels with just the decimals the step needs, never
//    "-0";
//  - log axes: a label at every decade, and at 2 and 5 of each decade when fewer than two
//    decades show;
//  - SI prefixes for a value range (47e-6 T reads 47 uT, 2e-3 rad/s reads 2 mrad/s).
// Plain C++ (no Qt): used by ui/ (Qt Charts) and ui/render (the report painter) alike.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace imuwb::ticks {

struct Linear {
    double step = 0.0;   // 1, 2 or 5 x 10^k
    double first = 0.0;  // the first tick at or above lo
    int decimals = 0;    // what a label of this step needs
    std::vector<double> values;
};

// About `target` ticks over [lo, hi]; empty values when the range is empty or not finite.
inline Linear linear(double lo, double hi, int target = 6) {
    Linear t;
    if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return t;
    const double raw = (hi - lo) / (target > 0 ? target : 1);
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    for (double f : {1.0, 2.0, 5.0, 10.0}) {
        t.step = f * mag;
        if (t.step >= 0.7 * raw) break;  // the nice step nearest to the wanted one
    }
    t.decimals = std::max(0, -static_cast<int>(std::floor(std::log10(t.step) + 1e-9)));
    t.first = std::ceil(lo / t.step - 1e-9) * t.step;
    for (double v = t.first; v <= hi + t.step * 1e-9; v += t.step) {
        t.values.push_back(std::abs(v) < t.step * 1e-9 ? 0.0 : v);
        if (t.values.size() > 200) break;
    }
    return t;
}

// The label of a linear tick: fixed decimals from the step, no "-0".
inline std::string label(double v, const Linear& t) {
    if (std::abs(v) < t.step * 1e-9) v = 0.0;
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*f", t.decimals, v);
    return buf;
}

// printf format of those labels ("%.2f"), for Qt's QValueAxis::setLabelFormat.
inline std::string label_format(const Linear& t) {
    return "%." + std::to_string(t.decimals) + "f";
}

struct Log {
    std::vector<double> major;  // every decade in range
    std::vector<double> minor;  // 2 and 5 of each decade, labelled when fewer than two decades
    bool label_minor = false;
};

inline Log logarithmic(double lo, double hi) {
    Log t;
    if (!(lo > 0) || !(hi >= lo) || !std::isfinite(hi)) return t;
    const double e0 = std::floor(std::log10(lo) + 1e-9), e1 = std::ceil(std::log10(hi) - 1e-9);
    for (double e = e0; e <= e1; e += 1) {
        const double d = std::pow(10.0, e);
        if (d >= lo * (1 - 1e-9) && d <= hi * (1 + 1e-9)) t.major.push_back(d);
        for (double f : {2.0, 5.0})
            if (f * d >= lo && f * d <= hi) t.minor.push_back(f * d);
    }
    t.label_minor = std::log10(hi / lo) < 2.0;
    return t;
}

// A log tick's label: "1e-04" style for decades far from 1, plain otherwise.
inline std::string log_label(double v) {
    char buf[32];
    const double e = std::log10(v);
    if (e >= -3 && e < 4)
        std::snprintf(buf, sizeof buf, "%g", v);
    else
        std::snprintf(buf, sizeof buf, "%.0e", v);
    return buf;
}

struct Prefix {
    double factor = 1.0;  // multiply values by it
    std::string symbol;   // "", "k", "m", "u" (ASCII) ...
    std::string display;  // the same with the micro sign, for screens
};

// The SI prefix that puts `max_abs` between 1 and 1000 (n, u, m, none, k, M).
inline Prefix prefix_for(double max_abs) {
    struct P {
        double f;
        const char* s;
        const char* d;
    };
    static const P table[] = {{1e9, "n", "n"}, {1e6, "u", "\u00b5"}, {1e3, "m", "m"},
                              {1.0, "", ""},   {1e-3, "k", "k"},     {1e-6, "M", "M"}};
    if (!(max_abs > 0) || !std::isfinite(max_abs)) return {};
    for (const P& p : table)
        if (max_abs * p.f < 1000.0 && (max_abs * p.f >= 1.0 || p.f == 1e9)) return {p.f, p.s, p.d};
    return {1e-6, "M", "M"};
}

}  // namespace imuwb::ticks
