// The shared sines and cosines of one configuration (configuration_trig.hpp) and every model
// function that takes them, against the formulation the model used before the table existed:
// each function below calls std::sin / std::cos on its own arguments, exactly as kinematics.cpp
// and dynamics.cpp did. The link angles, the kinematics and G use the same calls and must agree
// BIT FOR BIT; the pair differences, the pin angles and the cutting direction come from the
// angle-sum identities, so they and what is built from them (D, C, Γ, θ̈) must agree within a
// few units in the last place (4·ε on a unit sine or cosine, 1e-14 relative on a matrix),
// over a grid of the joint box and random poses beyond it.
#include <Eigen/Cholesky>
#include <bit>
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "firmware/model/configuration_trig.hpp"
#include "firmware/model/dynamics.hpp"
#include "firmware/model/force_sensor_frame.hpp"
#include "firmware/model/hydraulic_cylinders.hpp"
#include "firmware/model/kinematics.hpp"
#include "tests/model/reference_excavator.hpp"

namespace excavator::model {
namespace {

using testing::reference_excavator;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Bitwise equality of two fixed-size Eigen objects, with the first differing entry in hex
// float (exact) in the message.
template <typename A, typename B>
::testing::AssertionResult same_bits(const A& expected, const B& actual) {
  for (Eigen::Index r = 0; r < expected.rows(); ++r) {
    for (Eigen::Index c = 0; c < expected.cols(); ++c) {
      if (bits(expected(r, c)) != bits(actual(r, c))) {
        char text[160];
        std::snprintf(text, sizeof text, "entry (%ld, %ld): expected %a, got %a", static_cast<long>(r),
                      static_cast<long>(c), expected(r, c), actual(r, c));
        return ::testing::AssertionFailure() << text;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

// |expected − actual| ≤ tolerance, entry by entry, with the first entry beyond it in the message.
template <typename A, typename B>
::testing::AssertionResult within(const A& expected, const B& actual, double tolerance) {
  for (Eigen::Index r = 0; r < expected.rows(); ++r) {
    for (Eigen::Index c = 0; c < expected.cols(); ++c) {
      if (!(std::abs(expected(r, c) - actual(r, c)) <= tolerance)) {
        char text[200];
        std::snprintf(text, sizeof text, "entry (%ld, %ld): expected %.17g, got %.17g (tolerance %.3g)",
                      static_cast<long>(r), static_cast<long>(c), expected(r, c), actual(r, c), tolerance);
        return ::testing::AssertionFailure() << text;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

// A few units in the last place of the largest entry, times `scale`.
template <typename A, typename B>
::testing::AssertionResult within_relative(const A& expected, const B& actual, double scale) {
  return within(expected, actual, 1e-14 * scale * expected.cwiseAbs().maxCoeff());
}

constexpr double kUnitTolerance = 4.0 * std::numeric_limits<double>::epsilon();

// The direct call's own argument φi − φj (or θ + offset) is rounded to a unit in the last
// place of the angle, so both it and the identity are that far from the exact value: the
// tolerances grow with the largest angle (1 inside the joint box, up to ~22 beyond it).
double angle_scale(const JointVector& theta) {
  const JointVector phi(theta(0), theta(0) + theta(1), theta(0) + theta(1) + theta(2));
  return 1.0 + std::max(phi.cwiseAbs().maxCoeff(), theta.cwiseAbs().maxCoeff());
}

::testing::AssertionResult same_bits(double expected, double actual) {
  if (bits(expected) == bits(actual)) return ::testing::AssertionSuccess();
  char text[120];
  std::snprintf(text, sizeof text, "expected %a, got %a", expected, actual);
  return ::testing::AssertionFailure() << text;
}

std::string at(const JointVector& theta) {
  char text[120];
  std::snprintf(text, sizeof text, "at θ = (%.17g, %.17g, %.17g)", theta(0), theta(1), theta(2));
  return text;
}

// ---- The formulation before the shared table (kinematics.cpp and dynamics.cpp as they were) ----

PlaneVector direct_tip_position_m(const ExcavatorParameters& p, const JointVector& theta) {
  const double phi2 = theta(0);
  const double phi3 = phi2 + theta(1);
  const double phi4 = (theta(0) + theta(1)) + theta(2);  // in this order: θ.sum() is not on armhf
  const PlaneVector wrist(p.swing_offset_a1_m + p.boom.length_m * std::cos(phi2) + p.arm.length_m * std::cos(phi3),
                          p.boom.length_m * std::sin(phi2) + p.arm.length_m * std::sin(phi3));
  return wrist + p.bucket.length_m * PlaneVector(std::cos(phi4), std::sin(phi4));
}

TipJacobian direct_tip_jacobian(const ExcavatorParameters& p, const JointVector& theta) {
  const double phi2 = theta(0);
  const double phi3 = phi2 + theta(1);
  const double phi4 = phi3 + theta(2);
  const PlaneVector boom = p.boom.length_m * PlaneVector(-std::sin(phi2), std::cos(phi2));
  const PlaneVector arm = p.arm.length_m * PlaneVector(-std::sin(phi3), std::cos(phi3));
  const PlaneVector bucket = p.bucket.length_m * PlaneVector(-std::sin(phi4), std::cos(phi4));
  TipJacobian j;
  j.col(2) = bucket;
  j.col(1) = arm + bucket;
  j.col(0) = boom + arm + bucket;
  return j;
}

// Sᵀ·A·S in the model's order of sums (dynamics.cpp), so that a test can tell a sine computed
// directly from one computed by an identity, bit for bit.
JointMatrix congruence_with_s(const JointMatrix& a) {
  JointMatrix out;
  for (int i = 0; i < kJoints; ++i) {
    for (int j = 0; j < kJoints; ++j) {
      double sum = 0.0;
      for (int r = i; r < kJoints; ++r) {
        for (int c = j; c < kJoints; ++c) sum += a(r, c);
      }
      out(i, j) = sum;
    }
  }
  return out;
}

// All nine φi − φj evaluated by the C library, the diagonal and the mirrored pairs included.
RigidBodyTerms direct_rigid_body_terms(const ExcavatorParameters& p, const JointVector& theta,
                                       const JointVector& theta_dot, double payload_kg, CoriolisModel coriolis) {
  const double m2 = p.boom.mass_kg;
  const double m3 = p.arm.mass_kg;
  const double m4 = p.bucket.mass_kg + payload_kg;
  const double a2 = p.boom.length_m;
  const double a3 = p.arm.length_m;
  const double c2 = p.boom.com_from_joint_m;
  const double c3 = p.arm.com_from_joint_m;
  const double c4 = p.bucket.com_from_joint_m;
  JointMatrix k;
  k(0, 0) = p.boom.inertia_about_com_kg_m2 + m2 * c2 * c2 + (m3 + m4) * a2 * a2;
  k(1, 1) = p.arm.inertia_about_com_kg_m2 + m3 * c3 * c3 + m4 * a3 * a3;
  k(2, 2) = p.bucket.inertia_about_com_kg_m2 + m4 * c4 * c4;
  k(0, 1) = k(1, 0) = (m3 * c3 + m4 * a3) * a2;
  k(0, 2) = k(2, 0) = m4 * c4 * a2;
  k(1, 2) = k(2, 1) = m4 * c4 * a3;
  const JointVector gravity_moment(m2 * c2 + (m3 + m4) * a2, m3 * c3 + m4 * a3, m4 * c4);
  const JointVector phi(theta(0), theta(0) + theta(1), theta(0) + theta(1) + theta(2));
  const JointVector omega(theta_dot(0), theta_dot(0) + theta_dot(1), theta_dot(0) + theta_dot(1) + theta_dot(2));
  JointMatrix m_phi;
  JointMatrix c_phi;
  for (int i = 0; i < kJoints; ++i) {
    for (int j = 0; j < kJoints; ++j) {
      const double d = phi(i) - phi(j);
      m_phi(i, j) = k(i, j) * std::cos(d);
      c_phi(i, j) = k(i, j) * std::sin(d) * omega(j);
    }
  }
  JointVector g_phi;
  for (int i = 0; i < kJoints; ++i) g_phi(i) = p.gravity_m_s2 * gravity_moment(i) * std::cos(phi(i));
  RigidBodyTerms t;
  t.inertia_D = congruence_with_s(m_phi);
  t.coriolis_C = coriolis == CoriolisModel::full ? congruence_with_s(c_phi) : JointMatrix::Zero();
  t.gravity_G_Nm = JointVector(g_phi(0) + g_phi(1) + g_phi(2), g_phi(1) + g_phi(2), g_phi(2));
  return t;
}

JointVector direct_forward_dynamics(const ExcavatorParameters& p, const JointVector& theta,
                                    const JointVector& theta_dot, const JointVector& torque, double payload_kg) {
  const RigidBodyTerms t = direct_rigid_body_terms(p, theta, theta_dot, payload_kg, CoriolisModel::full);
  JointVector rhs = torque - t.gravity_G_Nm - friction_torque_Nm(p, theta_dot);
  rhs.noalias() -= t.coriolis_C * theta_dot;
  return t.inertia_D.llt().solve(rhs);
}

// ---- The states compared: a grid of the joint box, then random poses well beyond it ----

struct State {
  JointVector theta_rad;
  JointVector theta_dot_rad_s;
  JointVector torque_Nm;
  double payload_kg = 0.0;
};

std::vector<State> states() {
  const JointLimits& lim = reference_excavator().joint_limits;
  std::vector<State> out;
  const int n = 12;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      for (int k = 0; k <= n; ++k) {
        auto grid = [&](int joint, int step) {
          return lim.lower_rad(joint) + (lim.upper_rad(joint) - lim.lower_rad(joint)) * step / n;
        };
        State s;
        s.theta_rad = JointVector(grid(0, i), grid(1, j), grid(2, k));
        s.theta_dot_rad_s =
            JointVector(0.4 * std::cos(1.0 + i + 2 * j), -0.7 * std::sin(2.0 + j + k), 1.1 * std::cos(3.0 * k + i));
        s.torque_Nm = JointVector(2.0e5 * std::sin(i + 0.5 * k), -8.0e4 * std::cos(j + 0.3), 3.0e4 * std::sin(k - i));
        s.payload_kg = 170.0 * ((i + j + k) % 11);
        out.push_back(s);
      }
    }
  }
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> angle(-7.0, 7.0);  // beyond ±2π: argument reduction too
  std::uniform_real_distribution<double> rate(-3.0, 3.0);
  std::uniform_real_distribution<double> torque(-3.0e5, 3.0e5);
  for (int i = 0; i < 20000; ++i) {
    State s;
    s.theta_rad = JointVector(angle(rng), angle(rng), angle(rng));
    s.theta_dot_rad_s = JointVector(rate(rng), rate(rng), rate(rng));
    s.torque_Nm = JointVector(torque(rng), torque(rng), torque(rng));
    s.payload_kg = 1710.0 * (i % 7) / 6.0;
    out.push_back(s);
  }
  return out;
}

TEST(ConfigurationTrig, LinkAnglesAreTheKinematicSumsAndTheirDirectSinesAndCosines) {
  for (const State& s : states()) {
    const JointVector& t = s.theta_rad;
    const LinkAngleTrig link = link_angle_trig(t);
    // Added in sequence, ((θ2 + θ3) + θ4), as the model always has: Eigen's θ.sum() adds in this
    // order where it vectorises (x86-64, aarch64) but not with its scalar reduction (armhf).
    const JointVector phi(t(0), t(0) + t(1), (t(0) + t(1)) + t(2));
    ASSERT_TRUE(same_bits(phi, link.angle_rad)) << at(t);
    ASSERT_TRUE(same_bits(phi(2), bucket_angle_rad(t))) << at(t) << " (bucket_angle_rad adds in the same order)";
    for (int i = 0; i < kJoints; ++i) {
      ASSERT_TRUE(same_bits(std::cos(phi(i)), link.cos(i))) << at(t) << ", cos φ" << i;
      ASSERT_TRUE(same_bits(std::sin(phi(i)), link.sin(i))) << at(t) << ", sin φ" << i;
    }
  }
}

TEST(ConfigurationTrig, NearbyTableIsTheReferenceTurnedWithinAFewUlpOfTheDirectCall) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> step(-kNearAngle_rad / 2.0, kNearAngle_rad / 2.0);
  for (const State& s : states()) {
    const LinkAngleTrig reference = link_angle_trig(s.theta_rad);
    // A step of each joint; |δ| on the link angles up to 1.5·kNearAngle_rad, so both branches run.
    const JointVector theta = s.theta_rad + JointVector(step(rng), step(rng), step(rng));
    const LinkAngleTrig direct = link_angle_trig(theta);
    const LinkAngleTrig near = link_angle_trig_near(reference, theta);
    ASSERT_TRUE(same_bits(direct.angle_rad, near.angle_rad)) << at(theta);
    const double tolerance = kUnitTolerance * angle_scale(theta);
    ASSERT_TRUE(within(direct.cos, near.cos, tolerance)) << at(theta);
    ASSERT_TRUE(within(direct.sin, near.sin, tolerance)) << at(theta);
    if ((direct.angle_rad - reference.angle_rad).cwiseAbs().maxCoeff() > kNearAngle_rad) {
      ASSERT_TRUE(same_bits(direct.cos, near.cos)) << at(theta) << ": beyond kNearAngle_rad it is the direct call";
      ASSERT_TRUE(same_bits(direct.sin, near.sin)) << at(theta);
    }
  }
}

TEST(ConfigurationTrig, NearbyTableOfTheSamePoseIsTheReferenceAndNaNStaysNaN) {
  const JointVector theta(0.3, -1.1, -1.0);
  const LinkAngleTrig reference = link_angle_trig(theta);
  const LinkAngleTrig same = link_angle_trig_near(reference, theta);
  EXPECT_TRUE(same_bits(reference.cos, same.cos));  // δ = 0 turns by exactly nothing
  EXPECT_TRUE(same_bits(reference.sin, same.sin));
  const LinkAngleTrig nan = link_angle_trig_near(reference, JointVector(0.3, std::nan(""), -1.0));
  EXPECT_TRUE(std::isnan(nan.cos(1)) && std::isnan(nan.sin(2)));
  EXPECT_FALSE(std::isnan(nan.cos(0)));
}

TEST(ConfigurationTrig, PairTableGivesAllNineDifferencesWithinAFewUlpOfTheDirectCall) {
  // The table holds (0,1), (0,2), (1,2); the model takes (1,0), (2,0), (2,1) by symmetry and
  // the diagonal as cos 0 = 1, sin 0 = 0.
  const int index[3][3] = {{-1, 0, 1}, {0, -1, 2}, {1, 2, -1}};
  for (const State& s : states()) {
    const LinkAngleTrig link = link_angle_trig(s.theta_rad);
    for (const PairSines sines : {PairSines::computed, PairSines::omitted}) {
      const LinkPairTrig pair = link_pair_trig(link, sines);
      ASSERT_TRUE(pair.has_sines) << "the identities give the sines whatever was asked";
      const JointVector& phi = link.angle_rad;
      for (int i = 0; i < kJoints; ++i) {
        for (int j = 0; j < kJoints; ++j) {
          const double d = phi(i) - phi(j);
          const double cos_from_table = i == j ? 1.0 : pair.cos(index[i][j]);
          const double sin_from_table = i == j ? 0.0 : (i < j ? pair.sin(index[i][j]) : -pair.sin(index[i][j]));
          const double tolerance = kUnitTolerance * angle_scale(s.theta_rad);
          ASSERT_NEAR(std::cos(d), cos_from_table, tolerance)
              << at(s.theta_rad) << ", cos(φ" << i << " − φ" << j << ")";
          ASSERT_NEAR(std::sin(d), sin_from_table, tolerance)
              << at(s.theta_rad) << ", sin(φ" << i << " − φ" << j << ")";
        }
      }
    }
  }
}

TEST(ConfigurationTrig, PinAnglesAndCuttingDirectionFromTheTableAreWithinAFewUlpOfTheDirectCall) {
  const ExcavatorParameters& p = reference_excavator();
  const GeometryTrig geometry = geometry_trig(p);
  const HydraulicParameters& h = p.hydraulics;
  const double offsets[3] = {h.boom_geometry.pin_angle_offset_rad, h.arm_geometry.pin_angle_offset_rad,
                             h.bucket_linkage.bucket_pin_angle_rad};
  for (int i = 0; i < kJoints; ++i) {
    ASSERT_TRUE(same_bits(std::cos(offsets[i]), geometry.pin_offset_cos(i))) << "offset " << i;
    ASSERT_TRUE(same_bits(std::sin(offsets[i]), geometry.pin_offset_sin(i))) << "offset " << i;
  }
  ASSERT_TRUE(same_bits(std::cos(p.bucket_attack_offset_rad), geometry.attack_offset_cos));
  ASSERT_TRUE(same_bits(std::sin(p.bucket_attack_offset_rad), geometry.attack_offset_sin));
  for (const State& s : states()) {
    const ConfigurationTrig trig = configuration_trig(s.theta_rad, PairSines::omitted);
    const PinAngleTrig direct = pin_angle_trig(h, s.theta_rad);
    const PinAngleTrig shared = pin_angle_trig(geometry, trig);
    // θ3 and θ4 come from pair differences (their own few ulp), then one more identity.
    const double tolerance = 2.0 * kUnitTolerance * angle_scale(s.theta_rad);
    ASSERT_TRUE(within(direct.cos, shared.cos, tolerance)) << at(s.theta_rad);
    ASSERT_TRUE(within(direct.sin, shared.sin, tolerance)) << at(s.theta_rad);
    ASSERT_TRUE(within(bucket_cutting_direction(bucket_angle_rad(s.theta_rad), p.bucket_attack_offset_rad),
                       bucket_cutting_direction(trig.link, geometry), tolerance))
        << at(s.theta_rad);
  }
}

TEST(ConfigurationTrig, CylinderStateFromThePinTableMatchesTheDirectOneOverTheJointBox) {
  // Inside the joint box only: beyond it the bucket linkage passes its toggle positions, where
  // any rounding of the pin angle is amplified without bound (and no machine goes).
  const ExcavatorParameters& p = reference_excavator();
  const GeometryTrig geometry = geometry_trig(p);
  const JointLimits& lim = p.joint_limits;
  int assembled = 0;
  for (const State& s : states()) {
    if (!(s.theta_rad.array() >= lim.lower_rad.array()).all() ||
        !(s.theta_rad.array() <= lim.upper_rad.array()).all()) {
      continue;
    }
    const CylinderState direct = cylinder_state(p.hydraulics, s.theta_rad);
    const CylinderState shared =
        cylinder_state(p.hydraulics, pin_angle_trig(geometry, configuration_trig(s.theta_rad, PairSines::omitted)));
    ASSERT_EQ(direct.assembled, shared.assembled) << at(s.theta_rad);
    if (!direct.assembled) continue;
    ++assembled;
    ASSERT_TRUE(within(direct.length_m, shared.length_m, 1e-13)) << at(s.theta_rad);
    ASSERT_TRUE(within(direct.moment_arm_m, shared.moment_arm_m, 1e-11)) << at(s.theta_rad);
  }
  EXPECT_GT(assembled, 2000) << "too few poses assembled to compare";
}

TEST(ConfigurationTrig, KinematicsFromTheTableEqualTheDirectFormulaBitForBit) {
  const ExcavatorParameters& p = reference_excavator();
  for (const State& s : states()) {
    const LinkAngleTrig link = link_angle_trig(s.theta_rad);
    const PlaneVector tip = direct_tip_position_m(p, s.theta_rad);
    ASSERT_TRUE(same_bits(tip, tip_position_m(p, link))) << at(s.theta_rad);
    ASSERT_TRUE(same_bits(tip, tip_position_m(p, s.theta_rad))) << at(s.theta_rad);
    const TipJacobian j = direct_tip_jacobian(p, s.theta_rad);
    ASSERT_TRUE(same_bits(j, tip_jacobian(p, link))) << at(s.theta_rad);
    ASSERT_TRUE(same_bits(j, tip_jacobian(p, s.theta_rad))) << at(s.theta_rad);
    ASSERT_TRUE(same_bits(bucket_angle_rad(s.theta_rad), bucket_angle_rad(link))) << at(s.theta_rad);
  }
}

TEST(ConfigurationTrig, RigidBodyTermsFromTheTableMatchTheDirectFormula) {
  const ExcavatorParameters& p = reference_excavator();
  for (const CoriolisModel coriolis : {CoriolisModel::full, CoriolisModel::neglected}) {
    for (const State& s : states()) {
      const RigidBodyTerms expected =
          direct_rigid_body_terms(p, s.theta_rad, s.theta_dot_rad_s, s.payload_kg, coriolis);
      const ConfigurationTrig trig = configuration_trig(s.theta_rad, pair_sines_for(coriolis));
      for (const RigidBodyTerms& got :
           {rigid_body_terms(chain_coefficients(p, s.payload_kg), trig, s.theta_dot_rad_s, coriolis),
            rigid_body_terms(p, s.theta_rad, s.theta_dot_rad_s, s.payload_kg, coriolis)}) {
        const double scale = angle_scale(s.theta_rad);
        ASSERT_TRUE(within_relative(expected.inertia_D, got.inertia_D, scale)) << at(s.theta_rad) << ", D";
        if (coriolis == CoriolisModel::full) {
          ASSERT_TRUE(within_relative(expected.coriolis_C, got.coriolis_C, scale)) << at(s.theta_rad) << ", C";
        } else {
          ASSERT_TRUE(got.coriolis_C.isZero()) << at(s.theta_rad);
        }
        ASSERT_TRUE(same_bits(expected.gravity_G_Nm, got.gravity_G_Nm)) << at(s.theta_rad) << ", G";
      }
      ASSERT_TRUE(same_bits(rigid_body_terms(chain_coefficients(p, s.payload_kg), trig, s.theta_dot_rad_s).inertia_D,
                            inertia_matrix_D(chain_coefficients(p, s.payload_kg), trig)))
          << at(s.theta_rad);
    }
  }
}

TEST(ConfigurationTrig, ProductsThroughTheChainStructureEqualTheMatrixProducts) {
  const ExcavatorParameters& p = reference_excavator();
  for (const State& s : states()) {
    const ChainCoefficients chain = chain_coefficients(p, s.payload_kg);
    const ConfigurationTrig trig = configuration_trig(s.theta_rad, PairSines::computed);
    const RigidBodyTerms t = rigid_body_terms(chain, trig, s.theta_dot_rad_s);
    const JointVector v = s.torque_Nm / 1e5;  // some vector of order one
    // A few ulp of the terms' magnitudes: |D|·|v| and |C|·|θ̇| bound every partial sum.
    const double scale = 1e-14 * angle_scale(s.theta_rad);
    ASSERT_TRUE(within((t.inertia_D * v).eval(), inertia_times(chain, trig, v),
                       scale * t.inertia_D.cwiseAbs().maxCoeff() * v.cwiseAbs().maxCoeff() * 9.0))
        << at(s.theta_rad);
    ASSERT_TRUE(within((t.coriolis_C * s.theta_dot_rad_s).eval(), coriolis_torque_Nm(chain, trig, s.theta_dot_rad_s),
                       scale * t.coriolis_C.cwiseAbs().maxCoeff() * s.theta_dot_rad_s.cwiseAbs().maxCoeff() * 9.0))
        << at(s.theta_rad);
    ASSERT_TRUE(same_bits(t.gravity_G_Nm, gravity_torque_Nm(chain, trig))) << at(s.theta_rad);
  }
}

TEST(ConfigurationTrig, FullModelFromATableWithoutSinesComputesThemDirectly) {
  const ExcavatorParameters& p = reference_excavator();
  for (const State& s : states()) {
    const RigidBodyTerms expected =
        direct_rigid_body_terms(p, s.theta_rad, s.theta_dot_rad_s, s.payload_kg, CoriolisModel::full);
    ConfigurationTrig no_sines = configuration_trig(s.theta_rad, PairSines::omitted);
    no_sines.pair.sin.setZero();
    no_sines.pair.has_sines = false;
    const RigidBodyTerms got =
        rigid_body_terms(chain_coefficients(p, s.payload_kg), no_sines, s.theta_dot_rad_s, CoriolisModel::full);
    ASSERT_TRUE(same_bits(expected.coriolis_C, got.coriolis_C)) << at(s.theta_rad);
  }
}

TEST(ConfigurationTrig, ForwardDynamicsFromTheTableMatchesEigensLltOfTheDirectFormula) {
  const ExcavatorParameters& p = reference_excavator();
  for (const State& s : states()) {
    const JointVector expected = direct_forward_dynamics(p, s.theta_rad, s.theta_dot_rad_s, s.torque_Nm, s.payload_kg);
    const ConfigurationTrig trig = configuration_trig(s.theta_rad, PairSines::computed);
    // D's few-ulp differences, times its condition number.
    const double tolerance = 1e-11 * angle_scale(s.theta_rad) * expected.cwiseAbs().maxCoeff();
    ASSERT_TRUE(within(
        expected, forward_dynamics_rad_s2(p, chain_coefficients(p, s.payload_kg), trig, s.theta_dot_rad_s, s.torque_Nm),
        tolerance))
        << at(s.theta_rad);
    ASSERT_TRUE(within(expected, forward_dynamics_rad_s2(p, s.theta_rad, s.theta_dot_rad_s, s.torque_Nm, s.payload_kg),
                       tolerance))
        << at(s.theta_rad);
  }
}

TEST(ConfigurationTrig, NonFiniteAngleGivesNonFiniteTermsAsTheDirectFormulaDoes) {
  const ExcavatorParameters& p = reference_excavator();
  const double nan = std::nan("");
  const JointVector theta(0.3, nan, -1.0);
  const JointVector rate(0.1, 0.2, 0.3);
  const RigidBodyTerms expected = direct_rigid_body_terms(p, theta, rate, 0.0, CoriolisModel::full);
  const RigidBodyTerms got =
      rigid_body_terms(chain_coefficients(p, 0.0), configuration_trig(theta, PairSines::computed), rate);
  for (int i = 0; i < kJoints; ++i) {
    for (int j = 0; j < kJoints; ++j) {
      EXPECT_EQ(std::isnan(expected.inertia_D(i, j)), std::isnan(got.inertia_D(i, j))) << "D(" << i << ", " << j << ")";
      EXPECT_EQ(std::isnan(expected.coriolis_C(i, j)), std::isnan(got.coriolis_C(i, j)))
          << "C(" << i << ", " << j << ")";
    }
  }
  EXPECT_FALSE(got.inertia_D.allFinite());
}

}  // namespace
}  // namespace excavator::model
