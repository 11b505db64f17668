#include "firmware/model/positive_definite_solve.hpp"

#include <cmath>
#include <limits>

namespace excavator::model {

JointVector solve_positive_definite(const JointMatrix& a, const JointVector& b) {
  // Every line below is one step of Eigen's LLT (Cholesky/LLT.h, llt_inplace<Lower>::unblocked)
  // and of its solve (SolveTriangular.h, triangular_solver_unroller), in Eigen's order. The
  // two-term sums are commutative in IEEE arithmetic, so only the order of the steps matters.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Column 0: l00 = √a00, then the column below it divided by l00 (a division, as Eigen's
  // `A21 /= x` is, not a multiplication by the reciprocal).
  const double pivot0 = a(0, 0);
  if (pivot0 <= 0.0) return JointVector::Constant(nan);
  const double l00 = std::sqrt(pivot0);
  const double l10 = a(1, 0) / l00;
  const double l20 = a(2, 0) / l00;
  // Column 1: l11 = √(a11 − l10²); l21 = (a21 − l20·l10) / l11.
  const double pivot1 = a(1, 1) - l10 * l10;
  if (pivot1 <= 0.0) return JointVector::Constant(nan);
  const double l11 = std::sqrt(pivot1);
  const double l21 = (a(2, 1) - l20 * l10) / l11;
  // Column 2: l22 = √(a22 − (l20² + l21²)).
  const double pivot2 = a(2, 2) - (l20 * l20 + l21 * l21);
  if (pivot2 <= 0.0) return JointVector::Constant(nan);
  const double l22 = std::sqrt(pivot2);

  // L·y = b, top down.
  const double y0 = b(0) / l00;
  const double y1 = (b(1) - l10 * y0) / l11;
  const double y2 = (b(2) - (l20 * y0 + l21 * y1)) / l22;
  // Lᵀ·x = y, bottom up.
  const double x2 = y2 / l22;
  const double x1 = (y1 - l21 * x2) / l11;
  const double x0 = (y0 - (l10 * x1 + l20 * x2)) / l00;
  return JointVector(x0, x1, x2);
}

}  // namespace excavator::model
