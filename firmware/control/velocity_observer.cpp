#include "firmware/control/velocity_observer.hpp"

#include <Eigen/LU>
#include <cmath>

namespace excavator::control {

VelocityObserver::VelocityObserver(double subinterval_s, double bandwidth_rad_s) : h_s_(subinterval_s) {
  if (!(subinterval_s > 0.0) || !(bandwidth_rad_s > 0.0)) return;
  const double h = subinterval_s;
  Eigen::Matrix3d phi;
  phi << 1.0, h, 0.5 * h * h, 0.0, 1.0, h, 0.0, 0.0, 1.0;
  // Poles of (I − L·C)·Φ, all at z0: p(z) = (z − z0)³. Ackermann for the current estimator:
  // L = p(Φ)·[CΦ; CΦ²; CΦ³]⁻¹·[0 0 1]ᵀ with C = [1 0 0].
  const double z0 = std::exp(-bandwidth_rad_s * h);
  const Eigen::Matrix3d shifted = phi - z0 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d p_phi = shifted * shifted * shifted;
  Eigen::Matrix3d observability;
  const Eigen::Matrix3d phi2 = phi * phi;
  observability.row(0) = phi.row(0);
  observability.row(1) = phi2.row(0);
  observability.row(2) = (phi2 * phi).row(0);
  const Eigen::Vector3d l = p_phi * observability.inverse() * Eigen::Vector3d::UnitZ();
  if (l.allFinite()) gain_ = l;
}

void VelocityObserver::reset(const model::JointVector& theta_rad) {
  theta_rad_ = theta_rad;
  theta_dot_rad_s_.setZero();
  disturbance_rad_s2_.setZero();
}

void VelocityObserver::update(const model::JointVector& theta_rad, int subintervals,
                              const model::JointVector& commanded_rad_s2) {
  const double h = h_s_;
  for (int n = 0; n < subintervals; ++n) {
    const model::JointVector accel = commanded_rad_s2 + disturbance_rad_s2_;
    theta_rad_ += h * theta_dot_rad_s_ + (0.5 * h * h) * accel;
    theta_dot_rad_s_ += h * accel;
  }
  const model::JointVector innovation = theta_rad - theta_rad_;
  theta_rad_ += gain_(0) * innovation;
  theta_dot_rad_s_ += gain_(1) * innovation;
  disturbance_rad_s2_ += gain_(2) * innovation;
}

}  // namespace excavator::control
