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
/// Packed frames are queued and go out together at flush() (or before a lockstep wait).
/// No allocation after construction.
#include <cstdint>

#include "hal/can/can_bus.hpp"
#include "hal/io/controller_io.hpp"
#include "hal/io/loop_clock.hpp"
#include "hal/link/frame_packing.hpp"
#include "hal/link/frame_send_queue.hpp"
#include "hal/link/receive_verdict.hpp"
#include "hal/protocol/excavator_messages.hpp"
#include "hal/protocol/message_receiver.hpp"

namespace hal::link {

class ControllerLink final : public hal::io::ControllerIo {
 public:
  ControllerLink(can::CanBus& bus, hal::io::LoopClock& clock);

  void read_sensors(hal::io::SensorSnapshot& out) override;
  hal::io::SensorSetStatus read_next_sensor_set(hal::io::SensorSnapshot& out, std::int64_t deadline_ns,
                                                std::int64_t now_ns, std::uint64_t subinterval) override;
  void send_command(const io::CylinderForces& command_N) override;
  void send_syncs(std::uint32_t first_tick, std::uint32_t last_tick) override;
  void send_status(const hal::io::ControllerStatusReport& status) override;
  void flush() override;

  const RejectionCounters& rejections() const { return rejections_; }
  const SendCounters& sends() const { return sends_; }

 private:
  void drain();
  bool next_frame(can::CanFrame& frame);
  void hand_over(hal::io::SensorSnapshot& out);
  /// A sensor frame accepted with alive counter `counter`; commits the set once its three
  /// frames carry the same counter (readings of one subinterval are never mixed).
  void stage(std::uint8_t counter);
  void commit();
  void accept(const can::CanFrame& frame);

  can::CanBus& bus_;
  hal::io::LoopClock& clock_;
  protocol::MessageReceiver<protocol::EncoderBoomArm> boom_arm_rx_{3, 0};
  protocol::MessageReceiver<protocol::EncoderBucket> bucket_rx_{3, 0};
  protocol::MessageReceiver<protocol::BucketForce> force_rx_{3, 0};
  protocol::MessageReceiver<protocol::PlantStatus> plant_status_rx_{15, 0};
  std::uint64_t frames_seen_ = 0;  // the E2E receivers' notion of time (timeouts are the app's)
  hal::io::SensorSnapshot pending_;
  // The set being assembled: values and which of the three frames arrived, for one counter.
  struct StagedSet {
    int counter = -1;
    bool boom_arm = false, bucket = false, force = false;
    hal::io::SensorReading reading;
  } staged_;
  bool complete_since_read_ = false;  // a set was committed since the last hand-over
  int last_committed_counter_ = -1;
  std::int64_t committed_subinterval_ = -1;  // unwrapped from the counters

  RejectionCounters rejections_;
  SendCounters sends_;
  FrameSendQueue outgoing_;
  std::uint8_t command_counter_ = 0;
  std::uint8_t sync_counter_ = 0;
  std::uint8_t status_counter_ = 0;
};

}  // namespace hal::link
