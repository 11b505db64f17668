#pragma once
/// The controller's side of the HAL over a CAN bus: ControllerIo on top of a hal::can::CanBus
/// (SocketCAN or the virtual bus) and the codec generated from hal/excavator.dbc.
///
/// Receive path, per frame: identifier known and expected → E2E check (length, CRC with the
/// message's data ID, alive counter) → decode with DBC range check. Whatever fails is rejected
/// and counted (by reason); nothing is dropped silently. The plant-subinterval index of the
/// readings (SensorReading::source_tick) counts accepted encoder frames plus the frames the
/// alive counter shows were lost.
/// Send path: pack with the next alive counter; a frame whose values the DBC cannot carry
/// (saturated or invalid) is not sent and is counted (docs/PROTOCOL.md, encode policy).
/// No allocation after construction.
#include <cstdint>

#include "firmware/app/controller_io.hpp"
#include "hal/can/can_bus.hpp"
#include "hal/protocol/excavator_messages.hpp"
#include "hal/protocol/message_receiver.hpp"
#include "hal/link/receive_verdict.hpp"

namespace hal::link {

struct SendCounters {
  std::uint64_t sent = 0;
  std::uint64_t unencodable = 0;  ///< not sent: a value the DBC cannot carry
  std::uint64_t bus_refused = 0;  ///< not sent: the bus refused (tx buffer full, bus-off, …)
};

class ControllerLink final : public excavator::app::ControllerIo {
 public:
  ControllerLink(can::CanBus& bus, excavator::app::LoopClock& clock);

  void read_sensors(excavator::app::SensorSnapshot& out) override;
  bool read_next_sensor_set(excavator::app::SensorSnapshot& out, std::int64_t deadline_ns) override;
  void send_command(const excavator::model::CylinderForces& command_N) override;
  void send_sync(std::uint32_t tick) override;
  void send_status(const excavator::app::ControllerStatusReport& status) override;

  const RejectionCounters& rejections() const { return rejections_; }
  const SendCounters& sends() const { return sends_; }

 private:
  /// Receives and checks frames; with `stop_when_complete`, stops right after the frame that
  /// completes a sensor set.
  void drain(bool stop_when_complete);
  void hand_over(excavator::app::SensorSnapshot& out);
  void accept(const can::CanFrame& frame);
  bool complete() const { return have_boom_arm_ && have_bucket_ && have_force_; }
  template <typename Message>
  void transmit(const Message& msg, std::uint8_t& counter);

  can::CanBus& bus_;
  excavator::app::LoopClock& clock_;
  protocol::MessageReceiver<protocol::EncoderBoomArm> boom_arm_rx_{3, 0};
  protocol::MessageReceiver<protocol::EncoderBucket> bucket_rx_{3, 0};
  protocol::MessageReceiver<protocol::BucketForce> force_rx_{3, 0};
  protocol::MessageReceiver<protocol::PlantStatus> plant_status_rx_{15, 0};
  std::uint64_t frames_seen_ = 0;  // the E2E receivers' notion of time (timeouts are the app's)
  excavator::app::SensorSnapshot pending_;
  bool have_boom_arm_ = false;
  bool have_bucket_ = false;
  bool have_force_ = false;
  std::int64_t encoder_frames_ = -1;
  RejectionCounters rejections_;
  SendCounters sends_;
  std::uint8_t command_counter_ = 0;
  std::uint8_t sync_counter_ = 0;
  std::uint8_t status_counter_ = 0;
};

}  // namespace hal::link
