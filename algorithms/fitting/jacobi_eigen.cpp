#include "algorithms/fitting/jacobi_eigen.hpp"

#include <cmath>

namespace pickline::fitting {

namespace {

// Zeroes a(p, q) by the rotation of Golub & Van Loan's symmetric Schur step, choosing the smaller
// angle; accumulates the rotation into v.
void rotate(Eigen::Matrix3d& a, Eigen::Matrix3d& v, int p, int q) noexcept {
    const double apq = a(p, q);
    if (apq == 0.0) return;
    const double theta = (a(q, q) - a(p, p)) / (2.0 * apq);
    const double absTheta = std::fabs(theta);
    // For huge theta, theta^2 would overflow; t ~ 1 / (2 theta) there.
    const double t = absTheta > 1e150 ? 0.5 / theta
                                      : (theta >= 0.0 ? 1.0 : -1.0) /
                                            (absTheta + std::sqrt(theta * theta + 1.0));
    const double c = 1.0 / std::sqrt(t * t + 1.0);
    const double s = t * c;
    for (int k = 0; k < 3; ++k) {
        const double akp = a(k, p);
        const double akq = a(k, q);
        a(k, p) = c * akp - s * akq;
        a(k, q) = s * akp + c * akq;
    }
    for (int k = 0; k < 3; ++k) {
        const double apk = a(p, k);
        const double aqk = a(q, k);
        a(p, k) = c * apk - s * aqk;
        a(q, k) = s * apk + c * aqk;
    }
    a(p, q) = 0.0;
    a(q, p) = 0.0;
    for (int k = 0; k < 3; ++k) {
        const double vkp = v(k, p);
        const double vkq = v(k, q);
        v(k, p) = c * vkp - s * vkq;
        v(k, q) = s * vkp + c * vkq;
    }
}

}  // namespace

SymmetricEigen3 jacobiEigen3(const Eigen::Matrix3d& input, int sweeps) noexcept {
    Eigen::Matrix3d a;
    for (int r = 0; r < 3; ++r) {
        for (int c = r; c < 3; ++c) {
            a(r, c) = input(r, c);
            a(c, r) = input(r, c);
        }
    }
    Eigen::Matrix3d v = Eigen::Matrix3d::Identity();
    for (int sweep = 0; sweep < sweeps; ++sweep) {
        if (a(0, 1) == 0.0 && a(0, 2) == 0.0 && a(1, 2) == 0.0) break;
        rotate(a, v, 0, 1);
        rotate(a, v, 0, 2);
        rotate(a, v, 1, 2);
    }
    // Descending order by a fixed three-element sort; equal values keep their column order.
    int order[3] = {0, 1, 2};
    for (int i = 1; i < 3; ++i) {
        for (int j = i; j > 0 && a(order[j], order[j]) > a(order[j - 1], order[j - 1]); --j) {
            const int tmp = order[j];
            order[j] = order[j - 1];
            order[j - 1] = tmp;
        }
    }
    SymmetricEigen3 out;
    for (int i = 0; i < 3; ++i) {
        out.values(i) = a(order[i], order[i]);
        out.vectors.col(i) = v.col(order[i]);
    }
    return out;
}

}  // namespace pickline::fitting
