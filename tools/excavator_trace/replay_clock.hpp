#pragma once
/// The virtual time of a replay (excavator-trace replay, docs/TRACES.md): the node's LoopClock
/// and, for the plant, its PlantTicker, both on the ScriptedBus's clock, so that nothing sleeps
/// and time moves only when the node waits for it.
///
/// Lockstep: the node's time is the bus's. It moves only when the node waits for an answer the
/// trace does not hold yet (a reply timeout) or sleeps (safe hold's pause).
///
/// Real time: the node's time, the bus's and the recorded times are one axis (fed frames are
/// released at their recorded times). The node runs on its own schedule, except where its own
/// recorded frames show that a tick ran later: a tick one DBC cycle after a stream's previous
/// frame (10 ms for CylinderCommand, 1 ms for the sensor frames, 100 ms for a status frame) is
/// expected to send that stream's next recorded frame, and is taken to have started
/// `read_lead_ns` before that frame's recorded time if that is later than its schedule. So a
/// tick reads the bus when the recorded one did (its sensor set, or its command, is the one it
/// read), and a tick that was late is late in the replay too (the loop's overrun accounting and
/// catch-up rules see it as they did).
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>

#include "hal/can/scripted_bus.hpp"
#include "hal/io/loop_clock.hpp"
#include "hal/io/plant_ticker.hpp"
#include "tools/excavator_trace/replay_script.hpp"

namespace excavator::trace {

class ReplayClock final : public hal::io::LoopClock {
 public:
  /// Lockstep when `recorded` is null; real time on the recorded frames of `recorded` (which
  /// must outlive the clock). The node's time starts at `start_ns`, which the bus is set to.
  ReplayClock(hal::can::ScriptedBus& bus, const ReplayScript* recorded, std::int64_t start_ns,
              std::int64_t read_lead_ns);

  std::int64_t now_ns() override;
  /// Moves the node's time to `t_ns`, or later where the recorded frames say the tick began
  /// later (real time; see the top of this file).
  void sleep_until(std::int64_t t_ns) override;
  void yield() override {}

 private:
  struct StreamTiming {
    std::size_t sent = 0;                      // frames of the stream the node has sent
    std::optional<std::int64_t> last_tick_ns;  // scheduled start of the tick that sent the last
    std::int64_t last_start_ns = 0;            // ... and when it started
  };
  /// The frames sent in the tick that began at tick_start_ns_ (scheduled at tick_scheduled_ns_).
  void account_sent_frames();
  /// The start the recorded frames give the tick scheduled at `t_ns`, if any stream expects one.
  [[nodiscard]] std::optional<std::int64_t> recorded_start(std::int64_t t_ns) const;

  hal::can::ScriptedBus& bus_;
  const ReplayScript* recorded_;
  std::int64_t read_lead_ns_;
  std::int64_t node_now_ns_;
  std::int64_t tick_scheduled_ns_;
  std::size_t accounted_ = 0;
  std::map<std::uint16_t, StreamTiming> streams_;
};

/// The plant's real-time pacing on a ReplayClock, with a timerfd's count: wait_next() sleeps
/// until the next period boundary and reports how many boundaries the node's time has passed
/// since the last call (more than one where the recorded frames show a late tick).
class ReplayTicker final : public hal::io::PlantTicker {
 public:
  explicit ReplayTicker(ReplayClock& clock) : clock_(clock) {}
  void start(std::int64_t period_ns) override;
  std::uint64_t wait_next() override;
  std::int64_t origin_ns() const override { return origin_ns_; }

 private:
  ReplayClock& clock_;
  std::int64_t period_ns_ = 1;
  std::int64_t origin_ns_ = 0;
  std::int64_t next_ns_ = 0;
};

}  // namespace excavator::trace
