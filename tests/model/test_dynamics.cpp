// The rigid-body terms of Eq. (2), D(θ), C(θ, θ̇), G(θ) and β, of the default excavator,
// against an independent formulation (the links' centres of mass, differentiated numerically),
// the Lagrangian identities they must satisfy, and hand-computed static torques.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <gtest/gtest.h>
#include <vector>

#include "firmware/model/dynamics.hpp"
#include "tests/model/record_measurement.hpp"
#include "tests/model/reference_excavator.hpp"

namespace excavator::model {
namespace {

using testing::record_measurement;
using testing::reference_excavator;

// The most soil the bucket can carry: V_b = 0.9 m³ of the denser (lower-layer) soil, 1900 kg/m³.
constexpr double kFullBucketPayload_kg = 0.9 * 1900.0;

double grid_point(double lower, double upper, int i, int n) {
  return lower + (upper - lower) * static_cast<double>(i) / static_cast<double>(n);
}

/// A grid of the joint box with a distinct, non-trivial joint rate at each pose.
struct State {
  JointVector theta_rad;
  JointVector theta_dot_rad_s;
};
std::vector<State> states_over_the_joint_box(int steps) {
  const JointLimits& lim = reference_excavator().joint_limits;
  std::vector<State> states;
  for (int i = 0; i <= steps; ++i) {
    for (int j = 0; j <= steps; ++j) {
      for (int k = 0; k <= steps; ++k) {
        const JointVector theta(grid_point(lim.lower_rad(0), lim.upper_rad(0), i, steps),
                                grid_point(lim.lower_rad(1), lim.upper_rad(1), j, steps),
                                grid_point(lim.lower_rad(2), lim.upper_rad(2), k, steps));
        const JointVector rate(0.4 * std::cos(1.0 + i + 2 * j), -0.7 * std::sin(2.0 + j + k),
                               1.1 * std::cos(3.0 * k + i));
        states.push_back({theta, rate});
      }
    }
  }
  return states;
}

// ---- An independent model: centres of mass in the base frame, straight from the geometry ----

/// Centres of mass of boom, arm and bucket (the payload sits at the bucket's), m.
std::array<PlaneVector, 3> centres_of_mass_m(const ExcavatorParameters& p, const JointVector& theta) {
  const double phi2 = theta(0);
  const double phi3 = theta(0) + theta(1);
  const double phi4 = theta(0) + theta(1) + theta(2);
  const PlaneVector joint2(p.swing_offset_a1_m, 0.0);
  const PlaneVector boom_dir(std::cos(phi2), std::sin(phi2));
  const PlaneVector arm_dir(std::cos(phi3), std::sin(phi3));
  const PlaneVector bucket_dir(std::cos(phi4), std::sin(phi4));
  const PlaneVector joint3 = joint2 + p.boom.length_m * boom_dir;
  const PlaneVector joint4 = joint3 + p.arm.length_m * arm_dir;
  return {joint2 + p.boom.com_from_joint_m * boom_dir, joint3 + p.arm.com_from_joint_m * arm_dir,
          joint4 + p.bucket.com_from_joint_m * bucket_dir};
}

std::array<double, 3> link_masses_kg(const ExcavatorParameters& p, double payload_kg) {
  return {p.boom.mass_kg, p.arm.mass_kg, p.bucket.mass_kg + payload_kg};
}

std::array<double, 3> link_inertias_kg_m2(const ExcavatorParameters& p) {
  return {p.boom.inertia_about_com_kg_m2, p.arm.inertia_about_com_kg_m2, p.bucket.inertia_about_com_kg_m2};
}

/// D = Σ m·JᵥᵀJᵥ + I·JωᵀJω, with each centre of mass's Jacobian Jᵥ by central differences and
/// Jω the row of ones up to the link (link i turns at θ̇2 + … + θ̇i).
JointMatrix reference_inertia(const ExcavatorParameters& p, const JointVector& theta, double payload_kg) {
  constexpr double h = 1e-6;
  std::array<Eigen::Matrix<double, 2, kJoints>, 3> jv;
  for (int c = 0; c < kJoints; ++c) {
    JointVector step = JointVector::Zero();
    step(c) = h;
    const auto plus = centres_of_mass_m(p, theta + step);
    const auto minus = centres_of_mass_m(p, theta - step);
    for (std::size_t link = 0; link < 3; ++link) jv[link].col(c) = (plus[link] - minus[link]) / (2.0 * h);
  }
  const auto m = link_masses_kg(p, payload_kg);
  const auto inertia_about_com = link_inertias_kg_m2(p);
  JointMatrix d = JointMatrix::Zero();
  for (int link = 0; link < 3; ++link) {
    const auto l = static_cast<std::size_t>(link);
    JointVector j_omega = JointVector::Zero();
    j_omega.head(link + 1).setOnes();
    d += m[l] * jv[l].transpose() * jv[l] + inertia_about_com[l] * j_omega * j_omega.transpose();
  }
  return d;
}

/// Σ m·g·z of the centres of mass, J.
double reference_potential_energy(const ExcavatorParameters& p, const JointVector& theta, double payload_kg) {
  const auto com = centres_of_mass_m(p, theta);
  const auto m = link_masses_kg(p, payload_kg);
  double v = 0.0;
  for (std::size_t l = 0; l < 3; ++l) v += m[l] * p.gravity_m_s2 * com[l].y();
  return v;
}

JointMatrix inertia(const JointVector& theta, double payload_kg) {
  return rigid_body_terms(reference_excavator(), theta, JointVector::Zero(), payload_kg).inertia_D;
}

// ---- D ----

TEST(Dynamics, InertiaMatrixEqualsTheSumOverTheLinksOfTheirMassAndRotationalInertia) {
  const ExcavatorParameters& p = reference_excavator();
  for (const double payload : {0.0, kFullBucketPayload_kg}) {
    for (const State& s : states_over_the_joint_box(4)) {
      const JointMatrix d = inertia(s.theta_rad, payload);
      const JointMatrix expected = reference_inertia(p, s.theta_rad, payload);
      ASSERT_LT((d - expected).cwiseAbs().maxCoeff(), 1e-6 * expected.cwiseAbs().maxCoeff())
          << "payload " << payload << " kg, θ = " << s.theta_rad.transpose() << "\nD =\n"
          << d << "\nexpected\n"
          << expected;
    }
  }
}

TEST(Dynamics, InertiaMatrixIsSymmetricPositiveDefiniteOverTheJointBox) {
  double smallest_eigenvalue = 1e300;
  for (const double payload : {0.0, kFullBucketPayload_kg}) {
    for (const State& s : states_over_the_joint_box(8)) {
      const JointMatrix d = inertia(s.theta_rad, payload);
      ASSERT_LE((d - d.transpose()).cwiseAbs().maxCoeff(), 1e-12 * d.cwiseAbs().maxCoeff())
          << "D not symmetric at θ = " << s.theta_rad.transpose() << "\n"
          << d;
      const Eigen::SelfAdjointEigenSolver<JointMatrix> eig(d);
      const double lowest = eig.eigenvalues().minCoeff();
      smallest_eigenvalue = std::min(smallest_eigenvalue, lowest);
      // The bucket alone about joint 4 has I + m·c² = 60 + 432·0.6² = 215.5 kg·m²; D's smallest
      // eigenvalue cannot be far below such a link inertia. Tens of kg·m² is a sound floor.
      ASSERT_GT(lowest, 10.0) << "D not positive definite at θ = " << s.theta_rad.transpose() << "\n" << d;
    }
  }
  record_measurement("smallest_inertia_eigenvalue_kg_m2", smallest_eigenvalue);
}

TEST(Dynamics, PayloadAddsToTheBucketMassAsAPointMassAtItsCentreOfMass) {
  // Same D and G as a bucket that is 500 kg heavier with the same inertia about its centre of mass.
  ExcavatorParameters heavier = reference_excavator();
  heavier.bucket.mass_kg += 500.0;
  const JointVector theta(0.2, -1.8, -0.9);
  const JointVector rate(0.3, -0.2, 0.5);
  const RigidBodyTerms with_payload = rigid_body_terms(reference_excavator(), theta, rate, 500.0);
  const RigidBodyTerms heavier_bucket = rigid_body_terms(heavier, theta, rate, 0.0);
  EXPECT_LT((with_payload.inertia_D - heavier_bucket.inertia_D).norm(), 1e-9);
  EXPECT_LT((with_payload.coriolis_C - heavier_bucket.coriolis_C).norm(), 1e-9);
  EXPECT_LT((with_payload.gravity_G_Nm - heavier_bucket.gravity_G_Nm).norm(), 1e-9);
}

// ---- C ----

// Ḋ along the motion, by central differences: (D(θ + h·θ̇) − D(θ − h·θ̇)) / 2h.
JointMatrix inertia_rate(const State& s, double payload_kg) {
  constexpr double h = 1e-5;
  return (inertia(s.theta_rad + h * s.theta_dot_rad_s, payload_kg) -
          inertia(s.theta_rad - h * s.theta_dot_rad_s, payload_kg)) /
         (2.0 * h);
}

TEST(Dynamics, InertiaRateMinusTwiceCoriolisIsSkewSymmetric) {
  const ExcavatorParameters& p = reference_excavator();
  for (const double payload : {0.0, kFullBucketPayload_kg}) {
    for (const State& s : states_over_the_joint_box(5)) {
      const JointMatrix c = rigid_body_terms(p, s.theta_rad, s.theta_dot_rad_s, payload).coriolis_C;
      const JointMatrix d_dot = inertia_rate(s, payload);
      const JointMatrix n = d_dot - 2.0 * c;
      const double scale = d_dot.cwiseAbs().maxCoeff() + 1.0;
      ASSERT_LT((n + n.transpose()).cwiseAbs().maxCoeff(), 1e-7 * scale)
          << "θ = " << s.theta_rad.transpose() << ", θ̇ = " << s.theta_dot_rad_s.transpose() << "\nḊ − 2C =\n"
          << n;
      // Skew-symmetry means the velocity terms do no work: θ̇ᵀ·(Ḋ − 2C)·θ̇ = 0.
      ASSERT_LT(std::abs(s.theta_dot_rad_s.dot(n * s.theta_dot_rad_s)), 1e-7 * scale);
    }
  }
}

TEST(Dynamics, CoriolisTorqueIsTheLagrangianVelocityTermOfTheKineticEnergy) {
  // Skew-symmetry alone does not fix C·θ̇; Lagrange's equation does:
  //   C(θ, θ̇)·θ̇ = Ḋ·θ̇ − ∂/∂θ (½·θ̇ᵀ·D(θ)·θ̇)
  const ExcavatorParameters& p = reference_excavator();
  constexpr double h = 1e-5;
  for (const double payload : {0.0, kFullBucketPayload_kg}) {
    for (const State& s : states_over_the_joint_box(5)) {
      const JointVector c_theta_dot =
          rigid_body_terms(p, s.theta_rad, s.theta_dot_rad_s, payload).coriolis_C * s.theta_dot_rad_s;
      JointVector kinetic_gradient;
      for (int j = 0; j < kJoints; ++j) {
        JointVector step = JointVector::Zero();
        step(j) = h;
        const double plus = 0.5 * s.theta_dot_rad_s.dot(inertia(s.theta_rad + step, payload) * s.theta_dot_rad_s);
        const double minus = 0.5 * s.theta_dot_rad_s.dot(inertia(s.theta_rad - step, payload) * s.theta_dot_rad_s);
        kinetic_gradient(j) = (plus - minus) / (2.0 * h);
      }
      const JointVector expected = inertia_rate(s, payload) * s.theta_dot_rad_s - kinetic_gradient;
      ASSERT_LT((c_theta_dot - expected).cwiseAbs().maxCoeff(), 1e-6 * (expected.cwiseAbs().maxCoeff() + 1.0))
          << "θ = " << s.theta_rad.transpose() << ", θ̇ = " << s.theta_dot_rad_s.transpose()
          << ": C·θ̇ = " << c_theta_dot.transpose() << ", expected " << expected.transpose();
    }
  }
}

TEST(Dynamics, CoriolisVanishesAtRest) {
  const RigidBodyTerms t =
      rigid_body_terms(reference_excavator(), JointVector(0.4, -1.2, -0.6), JointVector::Zero(), 300.0);
  EXPECT_EQ(t.coriolis_C, JointMatrix::Zero());
}

TEST(Dynamics, ReducedModelHasNoCoriolisAndTheSameInertiaAndGravity) {
  const ExcavatorParameters& p = reference_excavator();
  for (const State& s : states_over_the_joint_box(3)) {
    const RigidBodyTerms full = rigid_body_terms(p, s.theta_rad, s.theta_dot_rad_s, 400.0, CoriolisModel::full);
    const RigidBodyTerms reduced = rigid_body_terms(p, s.theta_rad, s.theta_dot_rad_s, 400.0, CoriolisModel::neglected);
    ASSERT_EQ(reduced.coriolis_C, JointMatrix::Zero()) << "θ̇ = " << s.theta_dot_rad_s.transpose();
    ASSERT_EQ(reduced.inertia_D, full.inertia_D);
    ASSERT_EQ(reduced.gravity_G_Nm, full.gravity_G_Nm);
    // …and the reduced inverse dynamics is the full one without C·θ̇.
    const JointVector accel(0.5, -1.0, 2.0);
    const JointVector tau_full =
        inverse_dynamics_Nm(p, s.theta_rad, s.theta_dot_rad_s, accel, 400.0, CoriolisModel::full);
    const JointVector tau_reduced =
        inverse_dynamics_Nm(p, s.theta_rad, s.theta_dot_rad_s, accel, 400.0, CoriolisModel::neglected);
    ASSERT_LT((tau_full - tau_reduced - full.coriolis_C * s.theta_dot_rad_s).norm(), 1e-8 * tau_full.norm());
  }
}

// ---- G and V ----

TEST(Dynamics, PotentialEnergyIsTheWeightOfEachCentreOfMassTimesItsHeight) {
  const ExcavatorParameters& p = reference_excavator();
  for (const double payload : {0.0, 1500.0}) {
    for (const State& s : states_over_the_joint_box(4)) {
      const double expected = reference_potential_energy(p, s.theta_rad, payload);
      ASSERT_NEAR(potential_energy_J(p, s.theta_rad, payload), expected, 1e-9 * (std::abs(expected) + 1.0))
          << "θ = " << s.theta_rad.transpose();
    }
  }
}

TEST(Dynamics, GravityTorqueIsTheGradientOfThePotentialEnergy) {
  const ExcavatorParameters& p = reference_excavator();
  constexpr double h = 1e-6;
  for (const double payload : {0.0, 1500.0}) {
    for (const State& s : states_over_the_joint_box(5)) {
      const JointVector g = rigid_body_terms(p, s.theta_rad, s.theta_dot_rad_s, payload).gravity_G_Nm;
      JointVector numeric;
      for (int j = 0; j < kJoints; ++j) {
        JointVector step = JointVector::Zero();
        step(j) = h;
        numeric(j) =
            (potential_energy_J(p, s.theta_rad + step, payload) - potential_energy_J(p, s.theta_rad - step, payload)) /
            (2.0 * h);
      }
      ASSERT_LT((g - numeric).cwiseAbs().maxCoeff(), 1e-6 * (numeric.cwiseAbs().maxCoeff() + 1.0))
          << "payload " << payload << " kg, θ = " << s.theta_rad.transpose() << ": G = " << g.transpose()
          << ", ∂V/∂θ = " << numeric.transpose();
    }
  }
}

TEST(Dynamics, GravityTorqueOfTheLevelChainIsHandComputed) {
  // θ = 0: every link horizontal, so each joint carries g·Σ m·(horizontal lever) of the links
  // beyond it (the reference machine's masses and centre-of-mass offsets):
  //   joint 4: 9.81·432·0.60                                   =   2 542.75 N·m
  //   joint 3: 9.81·(735·1.00 + 432·(2.59 + 0.60))             =  20 729.31 N·m
  //   joint 2: 9.81·(1566·2.58 + 735·6.16 + 432·(7.75 + 0.60)) = 119 437.53 N·m
  const JointVector g =
      rigid_body_terms(reference_excavator(), JointVector::Zero(), JointVector::Zero(), 0.0).gravity_G_Nm;
  EXPECT_NEAR(g(2), 9.81 * 432.0 * 0.60, 1e-9);
  EXPECT_NEAR(g(1), 9.81 * (735.0 * 1.00 + 432.0 * 3.19), 1e-8);
  EXPECT_NEAR(g(0), 9.81 * (1566.0 * 2.58 + 735.0 * 6.16 + 432.0 * 8.35), 1e-7);
  EXPECT_NEAR(g(0), 119437.53, 0.01);
  // A payload of 100 kg at the bucket's centre of mass adds 9.81·100·(lever) at each joint.
  const JointVector g_loaded =
      rigid_body_terms(reference_excavator(), JointVector::Zero(), JointVector::Zero(), 100.0).gravity_G_Nm;
  EXPECT_NEAR(g_loaded(2) - g(2), 9.81 * 100.0 * 0.60, 1e-9);
  EXPECT_NEAR(g_loaded(1) - g(1), 9.81 * 100.0 * 3.19, 1e-8);
  EXPECT_NEAR(g_loaded(0) - g(0), 9.81 * 100.0 * 8.35, 1e-8);
}

// ---- T, β, forward and inverse dynamics ----

TEST(Dynamics, KineticEnergyIsTheSumOfTheLinksTranslationalAndRotationalEnergy) {
  const ExcavatorParameters& p = reference_excavator();
  constexpr double h = 1e-6;
  for (const State& s : states_over_the_joint_box(4)) {
    const double payload = 700.0;
    // Centre-of-mass velocities by central differences along the motion.
    const auto plus = centres_of_mass_m(p, s.theta_rad + h * s.theta_dot_rad_s);
    const auto minus = centres_of_mass_m(p, s.theta_rad - h * s.theta_dot_rad_s);
    const auto m = link_masses_kg(p, payload);
    const auto inertia_com = link_inertias_kg_m2(p);
    double expected = 0.0;
    double link_rate = 0.0;
    for (std::size_t l = 0; l < 3; ++l) {
      const PlaneVector v = (plus[l] - minus[l]) / (2.0 * h);
      link_rate += s.theta_dot_rad_s(static_cast<int>(l));
      expected += 0.5 * m[l] * v.squaredNorm() + 0.5 * inertia_com[l] * link_rate * link_rate;
    }
    ASSERT_NEAR(kinetic_energy_J(p, s.theta_rad, s.theta_dot_rad_s, payload), expected, 1e-6 * (expected + 1.0))
        << "θ = " << s.theta_rad.transpose() << ", θ̇ = " << s.theta_dot_rad_s.transpose();
  }
}

TEST(Dynamics, ViscousFrictionIsIssueTwosBetaTimesTheJointRate) {
  const JointVector tau = friction_torque_Nm(reference_excavator(), JointVector(0.1, -0.2, 0.3));
  EXPECT_NEAR(tau(0), 5000.0 * 0.1, 1e-12);
  EXPECT_NEAR(tau(1), 3000.0 * -0.2, 1e-12);
  EXPECT_NEAR(tau(2), 1000.0 * 0.3, 1e-12);
}

TEST(Dynamics, ForwardDynamicsInvertsInverseDynamics) {
  const ExcavatorParameters& p = reference_excavator();
  for (const double payload : {0.0, kFullBucketPayload_kg}) {
    for (const State& s : states_over_the_joint_box(4)) {
      const JointVector accel(1.5 * std::sin(s.theta_rad(2)), -2.0 * std::cos(s.theta_rad(0)),
                              3.0 * s.theta_dot_rad_s(1));
      const JointVector tau = inverse_dynamics_Nm(p, s.theta_rad, s.theta_dot_rad_s, accel, payload);
      const JointVector back = forward_dynamics_rad_s2(p, s.theta_rad, s.theta_dot_rad_s, tau, payload);
      ASSERT_LT((back - accel).cwiseAbs().maxCoeff(), 1e-9)
          << "θ = " << s.theta_rad.transpose() << ": θ̈ " << accel.transpose() << " came back as " << back.transpose();
      // And the other way round, from a torque.
      const JointVector torque(2.0e4 * std::cos(s.theta_rad(1)), -1.0e4, 3.0e3 * s.theta_dot_rad_s(2));
      const JointVector a = forward_dynamics_rad_s2(p, s.theta_rad, s.theta_dot_rad_s, torque, payload);
      ASSERT_LT((inverse_dynamics_Nm(p, s.theta_rad, s.theta_dot_rad_s, a, payload) - torque).cwiseAbs().maxCoeff(),
                1e-9 * 2.0e4);
    }
  }
}

TEST(Dynamics, InverseDynamicsIsEquationTwoTermByTerm) {
  const ExcavatorParameters& p = reference_excavator();
  const JointVector theta(-0.3, -2.0, -1.5);
  const JointVector rate(0.2, 0.6, -0.9);
  const JointVector accel(-0.4, 1.0, 2.5);
  const RigidBodyTerms t = rigid_body_terms(p, theta, rate, 250.0);
  const JointVector expected = t.inertia_D * accel + t.coriolis_C * rate + t.gravity_G_Nm + friction_torque_Nm(p, rate);
  EXPECT_LT((inverse_dynamics_Nm(p, theta, rate, accel, 250.0) - expected).norm(), 1e-9 * expected.norm());
}

}  // namespace
}  // namespace excavator::model
