#pragma once
/// The plant simulator's side of the bus: PlantIo on top of a hal::can::CanBus and the codec
/// generated from hal/excavator.dbc. Same receive rules as the controller's link (every
/// rejection counted by reason, foreign identifiers in the listened blocks included) and the
/// same encode policy. No allocation after construction.
#include <cstdint>

#include "hal/can/can_bus.hpp"
#include "hal/io/loop_clock.hpp"
#include "hal/io/plant_io.hpp"
#include "hal/link/frame_packing.hpp"
#include "hal/link/frame_send_queue.hpp"
#include "hal/link/receive_verdict.hpp"
#include "hal/protocol/excavator_messages.hpp"
#include "hal/protocol/message_receiver.hpp"

namespace hal::link {

class PlantLink final : public hal::io::PlantIo {
 public:
  PlantLink(can::CanBus& bus, hal::io::LoopClock& clock);

  void drain(hal::io::PlantInputs& out) override;
  bool wait_for_input(std::int64_t deadline_ns, std::int64_t now_ns) override;
  void send_sensors(const hal::io::SensorReading& sensors, std::uint64_t subinterval) override;
  void send_status(const hal::io::PlantStatusReport& status) override;
  void flush() override;

  const RejectionCounters& rejections() const { return rejections_; }
  const SendCounters& sends() const { return sends_; }

 private:
  void accept(const can::CanFrame& frame, hal::io::PlantInputs& out);

  can::CanBus& bus_;
  hal::io::LoopClock& clock_;
  protocol::MessageReceiver<protocol::CylinderCommand> command_rx_{3, 0};
  protocol::MessageReceiver<protocol::Sync> sync_rx_{3, 0};
  protocol::MessageReceiver<protocol::ControllerStatus> status_rx_{15, 0};
  std::uint64_t frames_seen_ = 0;
  hal::io::PlantInputs sticky_;  // what persists between drains (controller status)
  RejectionCounters rejections_;
  SendCounters sends_;
  std::uint8_t status_counter_ = 0;
  /// Sensor and status frames queued since the last flush(): a lockstep burst of SYNCs is
  /// answered with one bus call.
  FrameSendQueue outgoing_;
};

}  // namespace hal::link
