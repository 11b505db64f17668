#include "firmware/model/positive_definite_solve.hpp"

#include <limits>

namespace excavator::model {

JointVector solve_positive_definite_closed_form(const JointMatrix& a, const JointVector& b) {
  // A symmetric: its cofactor matrix is symmetric too, six distinct entries.
  const double a00 = a(0, 0), a10 = a(1, 0), a20 = a(2, 0), a11 = a(1, 1), a21 = a(2, 1), a22 = a(2, 2);
  const double c00 = a11 * a22 - a21 * a21;
  const double c10 = a21 * a20 - a10 * a22;
  const double c20 = a10 * a21 - a11 * a20;
  const double c11 = a00 * a22 - a20 * a20;
  const double c21 = a10 * a20 - a00 * a21;
  const double c22 = a00 * a11 - a10 * a10;
  const double det = a00 * c00 + a10 * c10 + a20 * c20;
  if (!(det > 0.0)) return JointVector::Constant(std::numeric_limits<double>::quiet_NaN());
  const double inv_det = 1.0 / det;
  return JointVector((c00 * b(0) + c10 * b(1) + c20 * b(2)) * inv_det, (c10 * b(0) + c11 * b(1) + c21 * b(2)) * inv_det,
                     (c20 * b(0) + c21 * b(1) + c22 * b(2)) * inv_det);
}

}  // namespace excavator::model
