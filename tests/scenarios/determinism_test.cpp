// The same configuration gives the same stroke bit for bit: the simulation is the reference that
// HIL runs and recorded traces are compared against, so any hidden state, uninitialised value or
// unseeded randomness must show up here as a differing bit.
#include <bit>
#include <cstdint>
#include <gtest/gtest.h>
#include <vector>

#include "tests/scenarios/simulated_dig.hpp"

namespace excavator::scenario_tests {
namespace {

// The row's 38 columns in trajectory.csv order, as bit patterns (so −0.0 ≠ 0.0 and NaN == NaN).
std::vector<std::uint64_t> column_bits(const tools::SampleRecord& r) {
  std::vector<std::uint64_t> bits;
  auto add = [&bits](double v) { bits.push_back(std::bit_cast<std::uint64_t>(v)); };
  auto add_all = [&add](const auto& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) add(v(i));
  };
  add(r.t_s);
  add_all(r.theta_d_rad);
  add_all(r.dtheta_d_rad_s);
  add_all(r.ddtheta_d_rad_s2);
  add_all(r.theta_rad);
  add_all(r.dtheta_rad_s);
  add_all(r.tip_d_m);
  add_all(r.tip_m);
  add(r.ft_N);
  add(r.fn_N);
  add_all(r.force_N);
  add_all(r.force_d_N);
  add_all(r.tau_ff_Nm);
  add_all(r.tau_Nm);
  add_all(r.cylinder_force_N);
  add(r.soil_volume_m3);
  add(r.bucket_mass_kg);
  add(r.bucket_mass_d_kg);
  return bits;
}

class Determinism : public ::testing::TestWithParam<DigCase> {};

TEST_P(Determinism, TwoRunsGiveBitIdenticalRows) {
  const tools::SimulationRun first = run_default_dig(GetParam());
  const tools::SimulationRun second = run_default_dig(GetParam());
  ASSERT_EQ(first.rows.size(), second.rows.size());
  for (std::size_t k = 0; k < first.rows.size(); ++k) {
    const std::vector<std::uint64_t> a = column_bits(first.rows[k]);
    ASSERT_EQ(a.size(), 38U) << "trajectory.csv has 38 columns";
    const std::vector<std::uint64_t> b = column_bits(second.rows[k]);
    for (std::size_t c = 0; c < a.size(); ++c) {
      ASSERT_EQ(a[c], b[c]) << "row " << k << ", column " << c << ": " << std::bit_cast<double>(a[c]) << " vs "
                            << std::bit_cast<double>(b[c]);
    }
  }
  EXPECT_EQ(std::bit_cast<std::uint64_t>(first.summary.soil_volume_m3),
            std::bit_cast<std::uint64_t>(second.summary.soil_volume_m3));
  EXPECT_EQ(first.saturated_commands, second.saturated_commands);
  EXPECT_EQ(first.end_stop_hits, second.end_stop_hits);
}

INSTANTIATE_TEST_SUITE_P(DefaultExcavator, Determinism, ::testing::ValuesIn(every_case()), DigCaseName());

}  // namespace
}  // namespace excavator::scenario_tests
