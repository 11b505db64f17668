// The age of a command's reading (tools/hil/sensor_set_latency.hpp) on hand-built logs: the
// plant's subinterval s scheduled at s ms, commands whose source ticks are known modulo 16.
#include "tools/hil/sensor_set_latency.hpp"

#include <cstdint>
#include <gtest/gtest.h>
#include <vector>

namespace excavator::tools {
namespace {

constexpr std::int64_t kMs = 1'000'000;

std::vector<plant::PlantStepRecord> plant_every_millisecond(std::uint64_t last_step) {
  std::vector<plant::PlantStepRecord> plant(last_step + 1);
  for (std::uint64_t s = 0; s <= last_step; ++s) {
    plant[s].step = s;
    plant[s].time_ns = static_cast<std::int64_t>(s) * kMs;
  }
  return plant;
}

app::ControllerSampleRecord command(std::int64_t time_ns, std::int64_t source_tick) {
  app::ControllerSampleRecord c;
  c.time_ns = time_ns;
  c.source_tick = source_tick;
  return c;
}

TEST(SensorSetLatency, EachCommandIsMatchedToTheLatestSubintervalWithItsCounter) {
  const std::vector<plant::PlantStepRecord> plant = plant_every_millisecond(40);
  // 20.3 ms, reading of subinterval 20: 0.3 ms. 30.5 ms, source tick 1028 (counted from
  // another origin, 1028 mod 16 = 4 = 20 mod 16): subinterval 20, the latest with counter 4
  // by then (36 comes later): 10.5 ms. 30.5 ms, source tick 29: 1.5 ms.
  const std::vector<app::ControllerSampleRecord> commands = {
      command(20 * kMs + 300'000, 20), command(30 * kMs + 500'000, 1028), command(30 * kMs + 500'000, 29)};
  const SensorSetLatency latency = sensor_set_latency(commands, plant);
  EXPECT_EQ(latency.commands, 3U);
  EXPECT_DOUBLE_EQ(latency.p50_us, 1500.0);  // nearest rank: the 2nd of 3
  EXPECT_DOUBLE_EQ(latency.p99_us, 10500.0);
  EXPECT_DOUBLE_EQ(latency.max_us, 10500.0);
}

TEST(SensorSetLatency, ACommandBeforeAnyMatchingSubintervalIsNotCounted) {
  const std::vector<plant::PlantStepRecord> plant = plant_every_millisecond(40);
  // At 2.5 ms only subintervals 0, 1 and 2 are scheduled; counter 9 is none of them.
  const std::vector<app::ControllerSampleRecord> commands = {command(2 * kMs + 500'000, 9), command(10 * kMs, 10)};
  const SensorSetLatency latency = sensor_set_latency(commands, plant);
  EXPECT_EQ(latency.commands, 1U);
  EXPECT_DOUBLE_EQ(latency.max_us, 0.0) << "subinterval 10 at 10 ms, the command at 10 ms";
}

TEST(SensorSetLatency, NoCommandsGiveNoFigures) {
  const SensorSetLatency latency = sensor_set_latency({}, plant_every_millisecond(5));
  EXPECT_EQ(latency.commands, 0U);
  EXPECT_EQ(latency.max_us, 0.0);
}

}  // namespace
}  // namespace excavator::tools
