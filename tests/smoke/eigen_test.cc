// Smoke test: Eigen's dense Cholesky solve and symmetric eigensolver against closed forms.
// Serial.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>

TEST(SmokeEigen, CholeskySolveOfSpdSystem)
{
  // A is SPD (diagonally dominant, symmetric, positive diagonal); b = A x* with x* = (1, 2, 3).
  Eigen::Matrix3d A;
  A << 4., 1., 0., //
    1., 3., 1.,    //
    0., 1., 2.;
  const Eigen::Vector3d x_exact(1., 2., 3.);
  const Eigen::Vector3d b(6., 10., 8.);
  ASSERT_EQ((A * x_exact - b).norm(), 0.) << "b must be A x* exactly (small integers)";

  const Eigen::LLT<Eigen::Matrix3d> llt(A);
  ASSERT_EQ(llt.info(), Eigen::Success);
  const Eigen::Vector3d x = llt.solve(b);

  // cond(A) < 10 here, so round-off leaves ~1e-15 relative; 1e-12 leaves ample margin.
  const double relative_error = (x - x_exact).norm() / x_exact.norm();
  EXPECT_LT(relative_error, 1e-12);
  std::printf("smoke.eigen: LLT solve relative error %.1e (tolerance 1e-12) -> %s\n",
              relative_error,
              relative_error < 1e-12 ? "PASS" : "FAIL");
}

TEST(SmokeEigen, EigenvaluesOfTridiagonalToeplitz)
{
  // tridiag(1, 2, 1) of size 3 has eigenvalues 2 + 2 cos(kπ/4), k = 1, 2, 3, i.e.
  // 2 − √2, 2, 2 + √2 (eigenvalues of a tridiagonal Toeplitz matrix, e.g. Strang,
  // Introduction to Linear Algebra).
  Eigen::Matrix3d T;
  T << 2., 1., 0., //
    1., 2., 1.,    //
    0., 1., 2.;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(T);
  ASSERT_EQ(solver.info(), Eigen::Success);
  const Eigen::Vector3d lambda = solver.eigenvalues(); // ascending
  const Eigen::Vector3d expected(2. - std::sqrt(2.), 2., 2. + std::sqrt(2.));

  // Symmetric eigenvalues are perfectly conditioned (Weyl): error ~ ε ‖T‖ ≈ 1e-15.
  const double max_error = (lambda - expected).cwiseAbs().maxCoeff();
  EXPECT_LT(max_error, 1e-12);
  std::printf("smoke.eigen: eigenvalues %.4f %.4f %.4f, max error %.1e (tolerance 1e-12) "
              "-> %s\n",
              lambda[0],
              lambda[1],
              lambda[2],
              max_error,
              max_error < 1e-12 ? "PASS" : "FAIL");
}
