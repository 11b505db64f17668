#pragma once
/// Where the operator's joystick deflections come from, sample by sample: a scripted joystick
/// (operator_script.hpp) or the keyboard (keyboard_joystick.hpp). Asked once per control
/// sample from the loop: O(1), no allocation, no blocking call.
#include "firmware/model/joint_space.hpp"
#include "tools/teleop/operator_script.hpp"

namespace excavator::teleop {

class DeflectionSource {
 public:
  DeflectionSource() = default;
  DeflectionSource(const DeflectionSource&) = delete;
  DeflectionSource& operator=(const DeflectionSource&) = delete;
  DeflectionSource(DeflectionSource&&) = delete;
  DeflectionSource& operator=(DeflectionSource&&) = delete;

  /// The deflections (boom, arm, bucket, each in [−1, 1]) at `t_s` after the teach began.
  [[nodiscard]] virtual model::JointVector deflection_at(double t_s) = 0;
  /// True once the operator's dig is over at `t_s`.
  [[nodiscard]] virtual bool ended_at(double t_s) const = 0;

 protected:
  ~DeflectionSource() = default;
};

/// The scripted joystick: the script's rows, held between them; over at its last row.
class ScriptedJoystick final : public DeflectionSource {
 public:
  /// Keeps a reference: `script` must outlive the joystick.
  explicit ScriptedJoystick(const OperatorScript& script) : script_(script) {}
  [[nodiscard]] model::JointVector deflection_at(double t_s) override { return script_.deflection_at(t_s); }
  [[nodiscard]] bool ended_at(double t_s) const override { return t_s >= script_.duration_s() - 1e-9; }

 private:
  const OperatorScript& script_;
};

}  // namespace excavator::teleop
