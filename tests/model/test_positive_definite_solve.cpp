// The written-out 3×3 Cholesky solve (positive_definite_solve.hpp): a hand-computed system,
// then bit-for-bit agreement with Eigen's LLT — the solve the plant's forward dynamics used
// before — on random positive definite matrices of every conditioning and on the excavator's
// own D over its joint box, and NaN (never a wrong finite answer) for a matrix that is not
// positive definite.
#include <Eigen/Cholesky>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <gtest/gtest.h>
#include <random>

#include "firmware/model/dynamics.hpp"
#include "firmware/model/positive_definite_solve.hpp"
#include "tests/model/reference_excavator.hpp"

namespace excavator::model {
namespace {

using testing::reference_excavator;

::testing::AssertionResult same_bits(const JointVector& expected, const JointVector& actual) {
  for (int i = 0; i < kJoints; ++i) {
    if (std::bit_cast<std::uint64_t>(expected(i)) != std::bit_cast<std::uint64_t>(actual(i))) {
      char text[120];
      std::snprintf(text, sizeof text, "entry %d: Eigen's LLT gives %a, got %a", i, expected(i), actual(i));
      return ::testing::AssertionFailure() << text;
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(PositiveDefiniteSolve, SolvesAHandComputedSystem) {
  // A = L·Lᵀ with L = [[2,0,0],[1,2,0],[0,1,1]]: A = [[4,2,0],[2,5,2],[0,2,2]]. For
  // x = (1, −1, 2): A·x = (4−2, 2−5+4, −2+4) = (2, 1, 2). Every step is exact in binary.
  JointMatrix a;
  a << 4, 2, 0, 2, 5, 2, 0, 2, 2;
  const JointVector x = solve_positive_definite(a, JointVector(2.0, 1.0, 2.0));
  EXPECT_EQ(x, JointVector(1.0, -1.0, 2.0));
}

TEST(PositiveDefiniteSolve, ReadsOnlyTheLowerTriangleAsEigensLltDoes) {
  JointMatrix a;
  a << 4, 2, 0, 2, 5, 2, 0, 2, 2;
  JointMatrix upper_garbage = a;
  upper_garbage(0, 1) = 1e9;
  upper_garbage(0, 2) = -7.0;
  upper_garbage(1, 2) = std::nan("");
  const JointVector b(2.0, 1.0, 2.0);
  EXPECT_EQ(solve_positive_definite(upper_garbage, b), solve_positive_definite(a, b));
  EXPECT_TRUE(same_bits(upper_garbage.llt().solve(b), solve_positive_definite(upper_garbage, b)));
}

TEST(PositiveDefiniteSolve, EqualsEigensLltBitForBitOnRandomPositiveDefiniteMatrices) {
  std::mt19937_64 rng(3141592653);
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  std::uniform_real_distribution<double> log_scale(-6.0, 6.0);
  for (int n = 0; n < 200000; ++n) {
    // A = Bᵀ·B + ε·I with entries scaled over twelve decades: condition numbers from 1 to ~1e12.
    JointMatrix m;
    for (int i = 0; i < kJoints; ++i) {
      for (int j = 0; j < kJoints; ++j) m(i, j) = entry(rng) * std::pow(10.0, log_scale(rng) / 3.0);
    }
    JointMatrix a = m.transpose() * m;
    a.diagonal().array() += std::pow(10.0, log_scale(rng));
    // Eigen's LLT reads the lower triangle; make the upper one differ in the last bit sometimes,
    // as a congruence summed in two orders can.
    if (n % 3 == 0) a(0, 2) = std::nextafter(a(0, 2), 1e300);
    const JointVector b(entry(rng) * 1e5, entry(rng), entry(rng) * 1e-3);
    ASSERT_TRUE(same_bits(a.llt().solve(b), solve_positive_definite(a, b))) << "matrix\n"
                                                                            << a << "\nb " << b.transpose();
  }
}

TEST(PositiveDefiniteSolve, EqualsEigensLltBitForBitOnTheExcavatorsInertiaMatrix) {
  const ExcavatorParameters& p = reference_excavator();
  const JointLimits& lim = p.joint_limits;
  const int n = 20;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      for (int k = 0; k <= n; ++k) {
        const JointVector theta(lim.lower_rad(0) + (lim.upper_rad(0) - lim.lower_rad(0)) * i / n,
                                lim.lower_rad(1) + (lim.upper_rad(1) - lim.lower_rad(1)) * j / n,
                                lim.lower_rad(2) + (lim.upper_rad(2) - lim.lower_rad(2)) * k / n);
        const JointMatrix d = rigid_body_terms(p, theta, JointVector::Zero(), 90.0 * k).inertia_D;
        const JointVector b(1.0e5 * std::sin(i + 0.1), -4.0e4 * std::cos(j), 2.5e4 * std::sin(k * 0.7));
        ASSERT_TRUE(same_bits(d.llt().solve(b), solve_positive_definite(d, b))) << "θ = " << theta.transpose();
      }
    }
  }
}

TEST(PositiveDefiniteSolve, NotPositiveDefiniteGivesNaNNotAWrongAnswer) {
  JointMatrix indefinite;
  indefinite << 1, 2, 0, 2, 1, 0, 0, 0, 1;  // eigenvalues 3, −1, 1
  JointMatrix singular = JointMatrix::Zero();
  JointMatrix negative = -JointMatrix::Identity();
  for (const JointMatrix& a : {indefinite, singular, negative}) {
    const JointVector x = solve_positive_definite(a, JointVector(1.0, 2.0, 3.0));
    EXPECT_TRUE(x.array().isNaN().all()) << "matrix\n" << a << "\ngave " << x.transpose();
  }
}

TEST(PositiveDefiniteSolve, NaNInTheRightHandSidePropagates) {
  const JointVector x = solve_positive_definite(JointMatrix::Identity(), JointVector(1.0, std::nan(""), 3.0));
  EXPECT_TRUE(std::isnan(x(1)));
}

}  // namespace
}  // namespace excavator::model
