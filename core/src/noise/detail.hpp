#pragma once
// Helpers shared by the noise methods (not installed).
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "imuwb/noise/noise_params.hpp"

namespace imuwb::noise::detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One usable Allan point: dev > 0, finite, with an edf (given or the white-FM fallback).
struct Pt {
    double tau = 0.0, dev = 0.0, edf = 0.0, hi = 0.0;
    double m = 0.0;      // averaging factor (tau / tau0)
    double bound = 0.0;  // one-sided kBoundConfidence upper confidence bound of dev
    std::int64_t n = 0;
    bool edf_fallback = false;
};

// No single noise term can be larger than the total: a term's sigma(tau) line must stay at or
// under the curve's one-sided 99.9 % upper confidence bound (dev sqrt(edf / chi2(0.001, edf)))
// at every tau with averaging factor m >= 10. Below m = 10 the sensor's own low-pass filter may
// pull the curve under the white-noise line, so those points are not held against a term.
inline constexpr double kBoundConfidence = 0.999;
inline constexpr double kBoundMinFactor = 10.0;
// Said in both methods' notes.
std::string bound_note();

// Where a term's line comes closest to (or rises above) the bound: ratio line / bound (> 1:
// the term is impossible) at tau.
struct BoundCheck {
    double ratio = 0.0;
    double tau = 0.0;
};
BoundCheck bound_check(const std::vector<Pt>& pts, Term t, double value);

// The usable points of a result, ascending tau.
std::vector<Pt> usable_points(const analysis::AllanResult& allan);

// Upper bound of a term's parameter from the whole curve: every term is non-negative, so
// basis(tau) p^2 <= bound(tau)^2 at every checked tau (m >= kBoundMinFactor; every point when
// none is). The largest value bound_check() accepts. NaN when there are no points.
double curve_upper_bound(const std::vector<Pt>& pts, Term t);

TermEstimate unresolved(Term t, SensorQuantity q, std::string reason, double upper_bound);

std::string fmt(double v, int digits = 3);

}  // namespace imuwb::noise::detail
