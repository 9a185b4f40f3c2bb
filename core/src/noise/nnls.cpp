#include "imuwb/noise/nnls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/QR>

namespace imuwb::noise {
namespace {

// Least squares on the passive set P; zero elsewhere.
Eigen::VectorXd solve_passive(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                              const std::vector<bool>& passive) {
    std::vector<Eigen::Index> cols;
    for (Eigen::Index j = 0; j < A.cols(); ++j)
        if (passive[static_cast<std::size_t>(j)]) cols.push_back(j);
    // Every column can leave the passive set in one inner step: a QR of no columns reads out of
    // bounds (Eigen's pivot search on an empty vector), so the solution is zero.
    if (cols.empty()) return Eigen::VectorXd::Zero(A.cols());
    Eigen::MatrixXd Ap(A.rows(), static_cast<Eigen::Index>(cols.size()));
    for (std::size_t k = 0; k < cols.size(); ++k)
        Ap.col(static_cast<Eigen::Index>(k)) = A.col(cols[k]);
    const Eigen::VectorXd sp = Ap.colPivHouseholderQr().solve(b);
    Eigen::VectorXd s = Eigen::VectorXd::Zero(A.cols());
    for (std::size_t k = 0; k < cols.size(); ++k)
        s(cols[k]) = sp(static_cast<Eigen::Index>(k));
    return s;
}

}  // namespace

NnlsResult nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int max_iterations) {
    const Eigen::Index n = A.cols();
    NnlsResult r;
    r.x = Eigen::VectorXd::Zero(n);
    if (n == 0 || A.rows() == 0 || A.rows() != b.size()) {
        r.converged = n == 0;
        r.residual_norm = b.norm();
        return r;
    }
    // A NaN or infinity (weights of a curve that is nearly zero somewhere) would make the QR's
    // pivot search read out of bounds: no solution instead.
    if (!A.allFinite() || !b.allFinite()) {
        r.residual_norm = std::numeric_limits<double>::quiet_NaN();
        return r;
    }
    if (max_iterations <= 0) max_iterations = static_cast<int>(3 * n + 10);
    const double tol = 10.0 * std::numeric_limits<double>::epsilon() *
                       A.cwiseAbs().colwise().sum().maxCoeff() *
                       static_cast<double>(std::max(A.rows(), n));
    std::vector<bool> passive(static_cast<std::size_t>(n), false);
    Eigen::VectorXd w = A.transpose() * (b - A * r.x);
    for (;;) {
        Eigen::Index t = -1;
        double best = tol;
        for (Eigen::Index j = 0; j < n; ++j) {
            if (!passive[static_cast<std::size_t>(j)] && w(j) > best) {
                best = w(j);
                t = j;
            }
        }
        if (t < 0) {
            r.converged = true;
            break;
        }
        if (r.iterations++ >= max_iterations) break;
        passive[static_cast<std::size_t>(t)] = true;
        for (int inner = 0; inner < 3 * n + 10; ++inner) {
            const Eigen::VectorXd s = solve_passive(A, b, passive);
            double alpha = std::numeric_limits<double>::infinity();
            for (Eigen::Index j = 0; j < n; ++j) {
                if (passive[static_cast<std::size_t>(j)] && s(j) <= 0.0) {
                    const double d = r.x(j) - s(j);
                    if (d > 0.0)
                        alpha = std::min(alpha, r.x(j) / d);
                    else
                        alpha = 0.0;
                }
            }
            if (!std::isfinite(alpha)) {  // all passive components positive
                r.x = s;
                break;
            }
            r.x += alpha * (s - r.x);
            for (Eigen::Index j = 0; j < n; ++j) {
                if (passive[static_cast<std::size_t>(j)] && r.x(j) <= tol) {
                    passive[static_cast<std::size_t>(j)] = false;
                    r.x(j) = 0.0;
                }
            }
        }
        w = A.transpose() * (b - A * r.x);
    }
    for (Eigen::Index j = 0; j < n; ++j)
        r.x(j) = std::max(0.0, r.x(j));
    r.residual_norm = (A * r.x - b).norm();
    return r;
}

}  // namespace imuwb::noise
