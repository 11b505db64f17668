#pragma once
/// x = A⁻¹·b for a symmetric positive definite 3×3 A (the inertia matrix D of Eq. (2)), by the
/// Cholesky factorisation A = L·Lᵀ written out for three joints.
///
/// It performs exactly the operations, in exactly the order, of Eigen 3.4's
/// `A.llt().solve(b)` for a fixed 3×3 matrix (unblocked factorisation of the lower triangle,
/// then the unrolled forward and back substitutions), so its result is bit for bit Eigen's
/// (tests/model/test_positive_definite_solve.cpp), without the generic code's loops over
/// dynamic blocks and its unused L1 norm: about a sixth of the instructions.
///
/// Only the lower triangle of A is read (as Eigen's LLT does), so a D whose two triangles
/// differ in the last bit gives Eigen's answer too. O(1), no allocation. Failure mode: a pivot
/// that is not positive (A not positive definite, which D never is for positive masses and
/// inertias) gives a vector of quiet NaN rather than a wrong finite answer; NaN in A or b
/// propagates to the result.
#include "firmware/model/joint_space.hpp"

namespace excavator::model {

[[nodiscard]] JointVector solve_positive_definite(const JointMatrix& a, const JointVector& b);

}  // namespace excavator::model
