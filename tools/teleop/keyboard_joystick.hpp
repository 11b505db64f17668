#pragma once
/// The keyboard as a joystick, in a terminal (excavator-teleop --keyboard): a terminal reports
/// key presses, not releases, so each joint's lever is latching: a press moves it a quarter of
/// its travel, space centres all three, q (or Enter) ends the dig:
///
///     boom    w +  s −        arm    e +  d −        bucket    r +  f −
///     (+ = the joint angle grows: boom up, arm out, bucket open; docs/MODEL.md)
///
/// A thread of its own reads the terminal (raw mode, restored on destruction); the loop reads
/// the levers through atomics: deflection_at() and ended_at() are O(1), lock-free, no
/// allocation. The dig also ends at kMaxOperatorScript_s.
#include <array>
#include <atomic>
#include <string>
#include <thread>

#include "tools/teleop/deflection_source.hpp"

namespace excavator::teleop {

class KeyboardJoystick final : public DeflectionSource {
 public:
  /// Opens `terminal` (e.g. /dev/tty) in raw mode and starts reading it. Throws
  /// std::runtime_error naming it when it cannot be opened or is not a terminal.
  explicit KeyboardJoystick(const std::string& terminal);
  KeyboardJoystick(const KeyboardJoystick&) = delete;
  KeyboardJoystick& operator=(const KeyboardJoystick&) = delete;
  KeyboardJoystick(KeyboardJoystick&&) = delete;
  KeyboardJoystick& operator=(KeyboardJoystick&&) = delete;
  /// Stops the reader and restores the terminal's mode.
  ~KeyboardJoystick();

  [[nodiscard]] model::JointVector deflection_at(double t_s) override;
  [[nodiscard]] bool ended_at(double t_s) const override;

  /// What a key does to the levers (`quarters`: each lever's position in quarters of its
  /// travel, −4..4); returns true when the key ends the dig. Exposed for tests.
  static bool apply_key(char key, std::array<int, 3>& quarters);

 private:
  void read_keys();

  int fd_ = -1;
  std::array<unsigned char, 64> saved_mode_{};  // struct termios, kept opaque here
  std::array<std::atomic<int>, 3> quarters_{};
  std::atomic<bool> ended_{false};
  std::atomic<bool> stop_{false};
  std::thread reader_;
};

}  // namespace excavator::teleop
