#pragma once
/// Sensor faults the plant simulator plays during a HIL dig, as a test rig does, so that the
/// fault campaign (tools/fault-campaign, docs/RELIABILITY.md) can show the controller's
/// reaction to what a cut cable or a seized encoder looks like on the bus:
/// - silence: no sensor frames at all for a number of subintervals (the controller's
///   watchdog, docs/RUNTIME.md);
/// - frozen encoders: the encoder frames keep coming, CRC and alive counter correct, but their
///   angles stay those of one subinterval (end-to-end protection cannot see it; only a
///   plausibility check can).
/// Both are counted from the subinterval of the plant's first accepted command, the start of
/// the controlled motion, whenever the controller's start-up ended. None is armed by default;
/// unarmed, the plant's frames are bit for bit those of a plant without this feature.
#include <cstdint>
#include <optional>
#include <string_view>

namespace excavator::plant {

struct SensorFaults {
  /// Subintervals after the first command at which the silence begins, and its length.
  std::uint64_t silence_after_subintervals = 0;
  std::uint64_t silence_subintervals = 0;
  /// Subintervals after the first command from which the encoders are frozen; none: never.
  std::optional<std::uint64_t> freeze_encoders_after_subintervals;

  /// True when the sensor frames of the subinterval `since_first_command` after the first
  /// command are not sent.
  [[nodiscard]] bool silenced(std::uint64_t since_first_command) const {
    return since_first_command >= silence_after_subintervals &&
           since_first_command - silence_after_subintervals < silence_subintervals;
  }
  /// True when the encoders report frozen angles at that subinterval.
  [[nodiscard]] bool frozen(std::uint64_t since_first_command) const {
    return freeze_encoders_after_subintervals && since_first_command >= *freeze_encoders_after_subintervals;
  }
};

/// Parses the command-line form `AFTER:COUNT` of a silence (two whole numbers, COUNT ≥ 1).
/// Throws std::invalid_argument with the reason.
[[nodiscard]] SensorFaults parse_sensor_silence(std::string_view text, SensorFaults faults);

}  // namespace excavator::plant
