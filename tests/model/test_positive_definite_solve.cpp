// The closed-form 3×3 solve of positive_definite_solve.hpp (the adjugate over the determinant,
// which the plant's forward dynamics uses): exact on a hand-computed system, independent of the
// upper triangle, within a small multiple of cond(A)·ε of Eigen's LLT on random positive definite
// matrices, within 1e-12 of it on the machine's own D over the joint box (whose condition number
// it bounds), and NaN, never a wrong finite answer, for a determinant that is not positive.
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <limits>
#include <random>

#include "firmware/model/dynamics.hpp"
#include "firmware/model/positive_definite_solve.hpp"
#include "tests/model/reference_excavator.hpp"

namespace excavator::model {
namespace {

using testing::reference_excavator;

// A = Mᵀ·M + δ·I, M's entries scaled over `decades` decades (δ over twice as many): random
// positive definite matrices with condition numbers from 1 up to about 10^(2·decades).
JointMatrix random_positive_definite(std::mt19937_64& rng, double decades) {
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  std::uniform_real_distribution<double> log_scale(-decades, decades);
  JointMatrix m;
  for (int i = 0; i < kJoints; ++i) {
    for (int j = 0; j < kJoints; ++j) m(i, j) = entry(rng) * std::pow(10.0, log_scale(rng) / 2.0);
  }
  JointMatrix a = m.transpose() * m;
  a.diagonal().array() += std::pow(10.0, log_scale(rng));
  return a;
}

// The machine's D at a 21³ grid over its joint box (the payload growing with the bucket angle's
// index), with a right-hand side of torques of the machine's size: f(θ, D, b) for each.
template <typename Check>
void for_each_inertia_over_the_joint_box(const Check& check) {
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
        if (!check(theta, d, b)) return;
      }
    }
  }
}

TEST(PositiveDefiniteSolveClosedForm, SolvesAHandComputedSystem) {
  // A = [[4,2,0],[2,5,2],[0,2,2]], det = 4·6 − 2·4 + 0 = 16. For x = (1, −1, 2):
  // A·x = (4−2, 2−5+4, −2+4) = (2, 1, 2). Every step is exact in binary.
  JointMatrix a;
  a << 4, 2, 0, 2, 5, 2, 0, 2, 2;
  EXPECT_EQ(solve_positive_definite_closed_form(a, JointVector(2.0, 1.0, 2.0)), JointVector(1.0, -1.0, 2.0));
}

TEST(PositiveDefiniteSolveClosedForm, ReadsOnlyTheLowerTriangle) {
  // D is summed as a congruence whose two triangles may differ in the last bit: the solve must
  // not depend on which one it reads.
  JointMatrix a;
  a << 4, 2, 0, 2, 5, 2, 0, 2, 2;
  JointMatrix upper_garbage = a;
  upper_garbage(0, 1) = 1e9;
  upper_garbage(0, 2) = -7.0;
  upper_garbage(1, 2) = std::nan("");
  const JointVector b(2.0, 1.0, 2.0);
  EXPECT_EQ(solve_positive_definite_closed_form(upper_garbage, b), solve_positive_definite_closed_form(a, b));
}

TEST(PositiveDefiniteSolveClosedForm, NaNInTheRightHandSidePropagates) {
  const JointVector x =
      solve_positive_definite_closed_form(JointMatrix::Identity(), JointVector(1.0, std::nan(""), 3.0));
  EXPECT_TRUE(std::isnan(x(1)));
}

TEST(PositiveDefiniteSolveClosedForm, MatchesEigensLltWithinConditionNumberTimesEpsilon) {
  std::mt19937_64 rng(2718281828);
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  for (int n = 0; n < 200000; ++n) {
    const JointMatrix a = random_positive_definite(rng, 2.0);
    const Eigen::SelfAdjointEigenSolver<JointMatrix> eigen(a);
    const double condition = eigen.eigenvalues().maxCoeff() / eigen.eigenvalues().minCoeff();
    const JointVector b(entry(rng) * 1e5, entry(rng), entry(rng) * 1e-3);
    const JointVector expected = a.llt().solve(b);
    const JointVector got = solve_positive_definite_closed_form(a, b);
    // Cramer's rule is not backward stable, but for three unknowns its forward error stays a
    // small multiple of cond·ε (17 at most over these matrices).
    const double tolerance = 32.0 * condition * std::numeric_limits<double>::epsilon() * expected.norm();
    ASSERT_LE((got - expected).norm(), tolerance) << "cond " << condition << ", matrix\n" << a;
  }
}

TEST(PositiveDefiniteSolveClosedForm, MatchesEigensLltWithin1e12OnTheExcavatorsInertiaMatrix) {
  double worst_condition = 0.0;
  double worst_relative = 0.0;
  for_each_inertia_over_the_joint_box([&](const JointVector& theta, const JointMatrix& d, const JointVector& b) {
    const Eigen::SelfAdjointEigenSolver<JointMatrix> eigen(d);
    worst_condition = std::max(worst_condition, eigen.eigenvalues().maxCoeff() / eigen.eigenvalues().minCoeff());
    const JointVector expected = d.llt().solve(b);
    const double relative = (solve_positive_definite_closed_form(d, b) - expected).norm() / expected.norm();
    worst_relative = std::max(worst_relative, relative);
    EXPECT_LE(relative, 1e-12) << "θ = " << theta.transpose();
    return relative <= 1e-12;
  });
  // The premise of the closed form (docs/PERFORMANCE.md): D is well conditioned on the machine.
  EXPECT_LT(worst_condition, 3e3);
  std::printf("D over the joint box: condition number ≤ %.0f, closed form vs LLT ≤ %.2g relative\n", worst_condition,
              worst_relative);
}

TEST(PositiveDefiniteSolveClosedForm, NotPositiveDefiniteGivesNaN) {
  JointMatrix negative_determinant;
  negative_determinant << 1, 2, 0, 2, 1, 0, 0, 0, 1;  // det −3
  for (const JointMatrix& a : {negative_determinant, JointMatrix::Zero().eval(), (-JointMatrix::Identity()).eval()}) {
    const JointVector x = solve_positive_definite_closed_form(a, JointVector(1.0, 2.0, 3.0));
    EXPECT_TRUE(x.array().isNaN().all()) << "matrix\n" << a << "\ngave " << x.transpose();
  }
}

}  // namespace
}  // namespace excavator::model
