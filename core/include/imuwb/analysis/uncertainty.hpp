#pragma once
// Uncertainty of Allan-family deviations (allan-variance.md section 4):
//  - power-law noise identification per tau by the lag-1 autocorrelation method
//    (Riley & Greenhall 2004),
//  - equivalent degrees of freedom by the exact Greenhall & Riley 2004 algorithm (Allan and
//    Hadamard families) and the SP 1065 TOTDEV formula,
//  - chi-square confidence intervals and the chi-square quantile function.
#include <cstdint>
#include <span>
#include "imuwb/common/samples.hpp"

#include "imuwb/analysis/allan.hpp"

namespace imuwb::analysis {

// Identified power-law exponent alpha (S_y(f) ~ f^alpha): 2 white PM, 1 flicker PM, 0 white FM,
// -1 flicker FM, -2 random-walk FM (and -3, -4 for Hadamard with dmax = 3).
struct NoiseId {
    int alpha = 0;
    bool known = false;  // false: fewer than 30 points at this m; alpha is then 0 (the caller may
                         // substitute the alpha of the previous tau)
};

// Fewest points the lag-1 method identifies from (Riley & Greenhall 2004).
inline constexpr std::size_t kLag1MinPoints = 30;

// Lag-1 autocorrelation noise identification at averaging factor m.
// Rate input: y averaged in non-overlapping blocks of m, linear trend removed.
// Phase input: every m-th point of x, quadratic trend removed.
// dmax = 2 for the Allan family (OADEV, ADEV, MDEV, TDEV, TOTDEV), 3 for Hadamard.
// Needs >= 30 points after decimation, else {0, false}. Non-finite values give {0, false}.
NoiseId identify_noise_lag1(Samples data, InputKind input, std::int64_t m, int dmax);

// Greenhall & Riley 2004 edf (the paper's "full" algorithm: exact sums up to Jmax = 100 terms,
// the tabulated large-sum limits beyond).
//   alpha: noise exponent in [-4, 2]; alpha + 2d must exceed 1, otherwise alpha is raised to the
//          smallest admissible value (2 - 2d) (the variance does not converge below it)
//   d: 1 first difference, 2 Allan, 3 Hadamard
//   m: averaging factor
//   F: filter factor, 1 for the modified variance (MVAR), m for the unmodified ones
//   S: stride factor, m for the overlapped estimators (stride tau0), 1 for non-overlapped
//      (stride tau) -- the paper's convention, estimator stride = tau / S
//   N: number of phase points (N + 1 for N rate samples)
// Returns 0 when the arguments are invalid or there is not one full term (N < m/F + m d).
double greenhall_edf(int alpha, int d, std::int64_t m, std::int64_t F, std::int64_t S,
                     std::int64_t N);

// The paper's "simple" form (its eq. 13): always the exact sum over J = min(M, (d+1) S) terms,
// never the tables; J grows with m for the overlapped estimators (cost O((d + 1) S)). For
// checking greenhall_edf; same arguments and invalid-argument rule.
double greenhall_edf_simple(int alpha, int d, std::int64_t m, std::int64_t F, std::int64_t S,
                            std::int64_t N);

// TOTDEV edf, NIST SP 1065 section 5.2.11: edf = b (T / tau) - c, T = record length (s),
// with (b, c) = (1.500, 0) white FM, (1.168, 0.222) flicker FM, (0.927, 0.358) RW FM.
// alpha > 0 uses the white FM coefficients here; alpha < -2 uses RW FM. (estimator_edf takes
// simple_edf for TOTDEV's phase noise instead, as Stable32 does.)
// Never below 1 when T > 0 and tau > 0; 0 for invalid input.
double totdev_edf(int alpha, double T, double tau);

// The simple edf formulas of NIST SP 1065 Table 5 (Stein 1985; for the non-overlapped Allan
// variance), N = n_phase phase points, alpha clamped to [-2, 2]. Never below 1; 0 for invalid
// input.
double simple_edf(int alpha, std::int64_t m, std::int64_t n_phase);

// B1 bias-ratio noise identification (Barnes 1969; Howe, Beard, Greenhall & Riley 2000), with the
// R(n) ratio to separate the phase noises, for the taus where the lag-1 method has too few points
// (as Stable32 does below 30 points):
//   M  = number of frequency averages at this m (floor((n_phase - 1) / m)), >= 2
//   b1 = var(averages, M - 1 denominator) / OAVAR(m)
//   rn = MVAR(m) / OAVAR(m) (NaN when MVAR has no term at this m)
// mu (sigma^2 ~ tau^mu) is the B1 theory nearest b1 on geometric-mean boundaries (mu = 2, 1, 0,
// -1 give alpha = -3, -2, -1, 0); below white FM (phase noise), R(n) against 1/m (white PM), the
// flicker-PM ratio and 1/2 (white FM) picks 2, 1 or 0. {0, false} for invalid input.
NoiseId identify_noise_b1(double b1, std::int64_t M, double rn, std::int64_t m, int dmax);
// True where identify_noise_b1 reads `rn` for this b1 and M (B1 says phase noise): elsewhere the
// MVAR pass that R(n) costs can be left out, the identification being the same.
bool b1_needs_rn(double b1, std::int64_t M, std::int64_t m, int dmax);
// Expected B1 for M averages and exponent mu (Howe et al. 2000, Table 3).
double b1_theory(std::int64_t M, int mu);

struct ConfidenceInterval {
    double lo = 0, hi = 0;
};

// Two-sided chi-square interval for a deviation with `edf` degrees of freedom at `level`
// (e.g. 0.682689 for 1 sigma): lo = dev sqrt(edf / chi2((1+level)/2, edf)),
// hi = dev sqrt(edf / chi2((1-level)/2, edf)). {dev, dev} when edf <= 0 or level invalid.
ConfidenceInterval confidence_interval(double dev, double edf, double level);

// Inverse CDF of the chi-square distribution with `dof` > 0 degrees of freedom: the x with
// P(X <= x) = p. 0 for p <= 0, +inf for p >= 1, NaN for dof <= 0 or NaN input.
double chi2_quantile(double p, double dof);

// CDF and survival function of chi-square(dof); NaN for dof <= 0.
double chi2_cdf(double x, double dof);
double chi2_sf(double x, double dof);

// edf of `e` at averaging factor m for noise alpha, given n_phase phase points (N + 1 for N rate
// samples) at period tau0. Uses greenhall_edf with the estimator's (d, F, S), totdev_edf for
// TOTDEV (T = (n_phase - 1) tau0). TDEV uses the MDEV edf.
double estimator_edf(Estimator e, int alpha, std::int64_t m, std::int64_t n_phase, double tau0);

// dmax for identify_noise_lag1: 3 for HDEV and OHDEV, 2 otherwise.
int noise_id_dmax(Estimator e) noexcept;

}  // namespace imuwb::analysis
