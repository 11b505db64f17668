// Error-frame accounting shared by every backend: each class counted, the bus-off and
// error-passive states followed, the controller's error counters kept. The frames below are
// built as a Linux CAN driver builds them (linux/can/error.h).
#include <gtest/gtest.h>

#include "hal/can/bus_health.hpp"

namespace hal::can {
namespace {

CanErrorFrame error_frame(std::uint32_t classes) {
  CanErrorFrame frame;
  frame.classes = classes;
  return frame;
}

TEST(BusHealth, CountsEachErrorClassOfAFrameOnceAndTheFrameOnce) {
  BusHealth health;
  record_error_frame(error_frame(error_class::kLostArbitration | error_class::kProtocol | error_class::kNoAck), health);
  record_error_frame(error_frame(error_class::kTxTimeout), health);
  record_error_frame(error_frame(error_class::kTransceiver | error_class::kBusError), health);
  const ErrorFrameCounts& counts = health.error_frames;
  EXPECT_EQ(counts.total, 3U);
  EXPECT_EQ(counts.lost_arbitration, 1U);
  EXPECT_EQ(counts.protocol_violation, 1U);
  EXPECT_EQ(counts.no_ack, 1U);
  EXPECT_EQ(counts.tx_timeout, 1U);
  EXPECT_EQ(counts.transceiver, 1U);
  EXPECT_EQ(counts.bus_error, 1U);
  EXPECT_EQ(counts.bus_off, 0U);
  EXPECT_EQ(counts.controller_problem, 0U);
  EXPECT_FALSE(health.bus_off);
  EXPECT_FALSE(health.error_passive);
}

TEST(BusHealth, BusOffHoldsUntilRestartOrAReceivedFrame) {
  BusHealth health;
  record_error_frame(error_frame(error_class::kBusOff), health);
  EXPECT_TRUE(health.bus_off);
  EXPECT_EQ(health.error_frames.bus_off, 1U);
  record_error_frame(error_frame(error_class::kRestarted), health);
  EXPECT_FALSE(health.bus_off);
  EXPECT_EQ(health.error_frames.restarted, 1U);

  record_error_frame(error_frame(error_class::kBusOff), health);
  record_data_frame_received(health);
  EXPECT_FALSE(health.bus_off) << "a bus-off controller receives nothing, so a frame disproves it";
  EXPECT_EQ(health.frames_received, 1U);
  EXPECT_EQ(health.error_frames.bus_off, 2U);
}

TEST(BusHealth, AFrameWithBothRestartAndBusOffLeavesTheBusOff) {
  BusHealth health;
  record_error_frame(error_frame(error_class::kRestarted | error_class::kBusOff), health);
  EXPECT_TRUE(health.bus_off);
}

TEST(BusHealth, ControllerReportsErrorPassiveAndBackToActiveWithItsCounters) {
  BusHealth health;
  CanErrorFrame passive = error_frame(error_class::kController | error_class::kErrorCounters);
  passive.data[kControllerStatusByte] = controller_status::kTxPassive;
  passive.data[kTxErrorCounterByte] = 128;  // error-passive starts at 128 (ISO 11898-1)
  passive.data[kRxErrorCounterByte] = 5;
  record_error_frame(passive, health);
  EXPECT_TRUE(health.error_passive);
  EXPECT_EQ(health.error_frames.controller_problem, 1U);
  EXPECT_EQ(health.error_frames.error_passive, 1U);
  EXPECT_EQ(health.tx_error_counter, 128);
  EXPECT_EQ(health.rx_error_counter, 5);

  record_data_frame_received(health);
  EXPECT_TRUE(health.error_passive) << "an error-passive controller still receives";

  CanErrorFrame warning = error_frame(error_class::kController);
  warning.data[kControllerStatusByte] = controller_status::kRxWarning;
  record_error_frame(warning, health);
  EXPECT_EQ(health.error_frames.controller_problem, 2U);
  EXPECT_EQ(health.error_frames.error_passive, 1U) << "a warning is not error-passive";
  EXPECT_EQ(health.tx_error_counter, 128) << "no counters in this frame: the last ones stay";

  CanErrorFrame active = error_frame(error_class::kController);
  active.data[kControllerStatusByte] = controller_status::kBackToActive;
  record_error_frame(active, health);
  EXPECT_FALSE(health.error_passive);
}

}  // namespace
}  // namespace hal::can
