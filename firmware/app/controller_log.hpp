#pragma once
/// The controller's record of each control sample of the stroke: what it measured and what
/// it commanded. Storage is the caller's (allocated once at start-up), filled in the loop
/// without allocation, written out after the dig by the host program. A full log stops
/// recording and counts what it dropped: nothing disappears silently.
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/control/digging_controller.hpp"
#include "hal/io/node_state.hpp"

namespace excavator::app {

struct ControllerSampleRecord {
  std::int64_t task_sample = 0;  ///< sample index from the start of the hold
  std::int64_t plan_sample = 0;  ///< plan sample k (−1 during the hold)
  std::uint64_t tick = 0;        ///< controller tick of the sample (from the start of the hold)
  std::int64_t source_tick = 0;  ///< plant subinterval of the reading used
  /// Real time: the loop clock when the command was sent. Lockstep: the machine's time of
  /// the reading used, source subinterval x subinterval (the time plant_steps.csv gives it).
  std::int64_t time_ns = 0;
  hal::io::ControllerState state = hal::io::ControllerState::hold;
  control::JointMeasurement measured;
  control::ControlOutput output;
};

class ControllerLog {
 public:
  explicit ControllerLog(std::span<ControllerSampleRecord> storage) : storage_(storage) {}
  void append(const ControllerSampleRecord& record) {
    if (size_ < storage_.size()) {
      storage_[size_++] = record;
    } else {
      ++dropped_;
    }
  }
  [[nodiscard]] std::span<const ControllerSampleRecord> records() const { return storage_.first(size_); }
  [[nodiscard]] std::uint64_t dropped() const { return dropped_; }

 private:
  std::span<ControllerSampleRecord> storage_;
  std::size_t size_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace excavator::app
