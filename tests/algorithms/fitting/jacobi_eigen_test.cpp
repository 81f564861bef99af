#include "algorithms/fitting/jacobi_eigen.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "algorithms/core/random.hpp"

namespace pickline::fitting {
namespace {

Eigen::Matrix3d randomSymmetric(Random& rng, double scale) {
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) {
        for (int c = r; c < 3; ++c) {
            m(r, c) = rng.uniform(-scale, scale);
            m(c, r) = m(r, c);
        }
    }
    return m;
}

void expectDecomposes(const Eigen::Matrix3d& a, const SymmetricEigen3& e, double tolerance) {
    const double scale = a.norm() > 0.0 ? a.norm() : 1.0;
    for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d v = e.vectors.col(i);
        EXPECT_NEAR(v.norm(), 1.0, 1e-12);
        EXPECT_LE((a * v - e.values(i) * v).norm(), tolerance * scale) << "pair " << i;
    }
    EXPECT_GE(e.values(0), e.values(1));
    EXPECT_GE(e.values(1), e.values(2));
    EXPECT_LE((e.vectors.transpose() * e.vectors - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(JacobiEigen, AgreesWithEigenSelfAdjointSolver) {
    Random rng(17);
    for (int trial = 0; trial < 500; ++trial) {
        const double scale = trial % 3 == 0 ? 1e4 : (trial % 3 == 1 ? 1.0 : 1e-3);
        Eigen::Matrix3d a = randomSymmetric(rng, scale);
        if (trial % 5 == 0) {
            // Covariance-like: positive semidefinite, one dominant direction.
            const double d0 = rng.uniform(-1, 1);
            const double d1 = rng.uniform(-1, 1);
            const double d2 = rng.uniform(-1, 1);
            const Eigen::Vector3d d(d0, d1, d2);
            a = 100.0 * d * d.transpose() + 0.01 * a * a.transpose();
        }
        const SymmetricEigen3 mine = jacobiEigen3(a);
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ref(a);
        ASSERT_EQ(ref.info(), Eigen::Success);
        const double norm = a.norm();
        for (int i = 0; i < 3; ++i) {
            // Eigen sorts ascending.
            EXPECT_NEAR(mine.values(i), ref.eigenvalues()(2 - i), 1e-12 * norm) << trial;
        }
        // Vectors agree up to sign where the eigenvalue is well separated.
        const double gap = ref.eigenvalues()(2) - ref.eigenvalues()(1);
        if (gap > 1e-6 * norm) {
            EXPECT_NEAR(std::fabs(mine.vectors.col(0).dot(ref.eigenvectors().col(2))), 1.0, 1e-9);
        }
        expectDecomposes(a, mine, 1e-12);
    }
}

TEST(JacobiEigen, DiagonalAndRepeatedEigenvalues) {
    const SymmetricEigen3 d = jacobiEigen3(Eigen::Vector3d(1.0, 3.0, 2.0).asDiagonal());
    EXPECT_EQ(d.values, Eigen::Vector3d(3.0, 2.0, 1.0));
    EXPECT_EQ(d.vectors.col(0), Eigen::Vector3d::UnitY());
    const Eigen::Matrix3d iso = 2.0 * Eigen::Matrix3d::Identity();
    const SymmetricEigen3 i = jacobiEigen3(iso);
    EXPECT_EQ(i.values, Eigen::Vector3d(2.0, 2.0, 2.0));
    Eigen::Matrix3d twoEqual;
    twoEqual << 2, 1, 0, 1, 2, 0, 0, 0, 3;  // eigenvalues 3, 3, 1
    const SymmetricEigen3 t = jacobiEigen3(twoEqual);
    EXPECT_NEAR(t.values(0), 3.0, 1e-15);
    EXPECT_NEAR(t.values(1), 3.0, 1e-15);
    EXPECT_NEAR(t.values(2), 1.0, 1e-15);
    expectDecomposes(twoEqual, t, 1e-14);
    expectDecomposes(Eigen::Matrix3d::Zero(), jacobiEigen3(Eigen::Matrix3d::Zero()), 0.0);
}

}  // namespace
}  // namespace pickline::fitting
