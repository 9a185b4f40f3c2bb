#pragma once
// Small dense nonlinear least squares for the static-pose calibration (imu_static.cpp):
// Levenberg-Marquardt with Marquardt's diagonal scaling and Nielsen's damping update, and the
// conditioning and standard errors of a solution. Private to core/src/calib.
//
// Dynamic sizes, LU and JacobiSVD (no QR preconditioner) only: Eigen's LDLT and eigen-solvers
// instantiate kernels with GCC 12 -Wmaybe-uninitialized false positives (-Werror builds).
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include <Eigen/Dense>

namespace imuwb::calib::detail {

// r(x) and, when J is not null, dr/dx; false when it cannot be evaluated.
using ResidualFn =
    std::function<bool(const Eigen::VectorXd& x, Eigen::VectorXd& r, Eigen::MatrixXd* J)>;

struct LmResult {
    bool ok = false;
    bool cancelled = false;
    bool converged = false;
    double cost = 0.0;  // 0.5 |r|^2
    int iterations = 0;
};

inline bool finite_eval(const ResidualFn& f, const Eigen::VectorXd& x, Eigen::VectorXd& r,
                        Eigen::MatrixXd* J) {
    return f(x, r, J) && r.size() > 0 && r.allFinite() && (J == nullptr || J->allFinite());
}

inline LmResult levenberg_marquardt(Eigen::VectorXd& x, const ResidualFn& f, int max_iterations,
                                    const std::function<bool()>& keep_going) {
    LmResult res;
    Eigen::VectorXd r, rn;
    Eigen::MatrixXd J;
    if (!finite_eval(f, x, r, &J)) return res;
    double cost = 0.5 * r.squaredNorm();
    double lambda = 1e-4, nu = 2.0;
    while (res.iterations < max_iterations && !res.converged) {
        if (keep_going && !keep_going()) {
            res.cancelled = true;
            return res;
        }
        ++res.iterations;
        const Eigen::MatrixXd A = J.transpose() * J;
        const Eigen::VectorXd g = J.transpose() * r;
        const Eigen::VectorXd diag = A.diagonal();
        // Through data(): GCC 12's -Wnull-dereference sees a possibly empty vector in maxCoeff().
        if (diag.size() == 0 || diag.data() == nullptr) return res;
        const double dmax = *std::max_element(diag.data(), diag.data() + diag.size());
        if (cost == 0.0 || !(dmax > 0) || g.lpNorm<Eigen::Infinity>() == 0.0) {
            res.converged = true;
            break;
        }
        const Eigen::VectorXd D = diag.cwiseMax(1e-12 * dmax);
        for (;;) {
            Eigen::MatrixXd M = A;
            M.diagonal() += lambda * D;
            const Eigen::VectorXd step = M.partialPivLu().solve(-g);
            if (step.allFinite()) {
                const Eigen::VectorXd xn = x + step;
                if (finite_eval(f, xn, rn, nullptr)) {
                    const double cn = 0.5 * rn.squaredNorm();
                    if (cn < cost) {
                        const double predicted = -(g.dot(step) + 0.5 * step.dot(A * step));
                        const double rho = predicted > 0 ? (cost - cn) / predicted : 1.0;
                        lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
                        nu = 2.0;
                        res.converged =
                            cost - cn <= 1e-14 * cost || step.norm() <= 1e-12 * (x.norm() + 1e-12);
                        x = xn;
                        cost = cn;
                        if (!finite_eval(f, x, r, &J)) return res;
                        break;
                    }
                }
            }
            lambda *= nu;
            nu *= 2.0;
            if (lambda > 1e16) {  // no step lowers the cost: a minimum to working precision
                res.converged = true;
                break;
            }
        }
    }
    res.ok = true;
    res.cost = cost;
    return res;
}

// Condition number of J with unit columns; infinity for a zero column.
inline double scaled_condition(const Eigen::MatrixXd& J) {
    Eigen::MatrixXd Jn = J;
    for (Eigen::Index j = 0; j < Jn.cols(); ++j) {
        const double nj = Jn.col(j).norm();
        if (!(nj > 0)) return std::numeric_limits<double>::infinity();
        Jn.col(j) /= nj;
    }
    // Singular values of the small normal matrix (their roots are J's). JacobiSVD without a QR
    // preconditioner (the matrix is square), not an eigen-solver or LDLT: those instantiate Eigen
    // kernels with GCC 12 -Wmaybe-uninitialized false positives, which break -Werror builds.
    const Eigen::JacobiSVD<Eigen::MatrixXd, Eigen::NoQRPreconditioner> svd(Jn.transpose() * Jn);
    const Eigen::VectorXd sv = svd.singularValues();  // descending
    // Through data(): GCC 12's -Wnull-dereference sees a possibly empty vector in sv(i).
    const double* v = sv.data();
    if (sv.size() == 0 || v == nullptr || !(v[sv.size() - 1] > 0))
        return std::numeric_limits<double>::infinity();
    return std::sqrt(v[0] / v[sv.size() - 1]);
}

// 1-sigma standard errors of the parameters from the residual scatter: sqrt(s^2 diag((J^T J)^-1)),
// s^2 = |r|^2 / (m - n). Empty when there is no redundancy (m <= n); infinite for a singular
// J^T J.
inline std::vector<double> standard_errors(const Eigen::MatrixXd& J, const Eigen::VectorXd& r) {
    const Eigen::Index m = J.rows(), n = J.cols();
    if (m <= n) return {};
    const double s2 = r.squaredNorm() / static_cast<double>(m - n);
    Eigen::MatrixXd A = J.transpose() * J;
    Eigen::VectorXd d = A.diagonal().cwiseSqrt();
    std::vector<double> se(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
    // Through data(): GCC 12's -Wnull-dereference sees a possibly empty vector in minCoeff().
    if (d.size() != n || d.data() == nullptr ||
        !(*std::min_element(d.data(), d.data() + n) > 0))
        return se;
    const Eigen::VectorXd dinv = d.cwiseInverse();
    A = dinv.asDiagonal() * A * dinv.asDiagonal();
    const Eigen::JacobiSVD<Eigen::MatrixXd, Eigen::NoQRPreconditioner> svd(
        A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::VectorXd sv = svd.singularValues();
    if (sv.size() != n || sv.data() == nullptr || !(sv.data()[n - 1] > 1e-15 * sv.data()[0]))
        return se;
    const Eigen::MatrixXd inv =
        svd.matrixV() * sv.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
    for (Eigen::Index j = 0; j < n; ++j)
        se[static_cast<std::size_t>(j)] = std::sqrt(s2 * std::max(0.0, inv(j, j))) * dinv(j);
    return se;
}

}  // namespace imuwb::calib::detail
