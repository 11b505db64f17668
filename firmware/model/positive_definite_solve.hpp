#pragma once
/// x = A⁻¹·b for a symmetric positive definite 3×3 A (the inertia matrix D of Eq. (2)), in
/// closed form: x = adj(A)·b / det(A), from the lower triangle.
///
/// 30 products, one division and no square root: far shorter chains of dependent operations
/// than a Cholesky factorisation's three square roots and nine divisions, which is what the
/// plant's four RK4 stages per subinterval wait on. Cramer's rule is not backward stable, but
/// for three unknowns its forward error is a small multiple of cond(A)·ε, and D's condition
/// number stays below 3000 over the machine's joint box, where the result is within 1e-14
/// relative of Eigen's LLT solve (tests/model/test_positive_definite_solve.cpp).
///
/// O(1), no allocation. Failure mode: a determinant that is not positive (A not positive
/// definite, which D never is for positive masses and inertias) gives a vector of quiet NaN
/// rather than a wrong finite answer; NaN in A or b propagates to the result.
#include "firmware/model/joint_space.hpp"

namespace excavator::model {

[[nodiscard]] JointVector solve_positive_definite_closed_form(const JointMatrix& a, const JointVector& b);

}  // namespace excavator::model
