#pragma once
/// A scripted joystick: what an operator does with the three levers of an excavator, as a CSV
/// file excavator-teleop plays back (docs/TEACH_AND_REPEAT.md, "Operator script"):
///
///     # comments and blank lines are skipped
///     t_s,boom,arm,bucket
///     0.00,0,0,0
///     0.40,-0.6,0.3,0       boom down, arm in, from 0.40 s on
///     ...
///     3.50,0,0,0            the last row ends the script (its deflections must be zero)
///
/// Deflections are in [−1, 1] (−1..1 of the joint's teleop.max_rate_rad_s, positive = the joint
/// angle grows) and are held from their row's time to the next row's. The first row is at
/// t_s = 0, times grow strictly, the script lasts at most kMaxOperatorScript_s.
///
/// Start-up code: parse() allocates and throws; deflection_at() is O(1) amortised when asked
/// for growing times (the loop's case), no allocation.
#include <cstddef>
#include <filesystem>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/model/joint_space.hpp"

namespace excavator::teleop {

/// A taught plan is at most the firmware's plan table (2048 samples of 0.01 s): a script
/// longer than this could not be repeated.
inline constexpr double kMaxOperatorScript_s = 20.0;

/// A script that cannot be played: what() is "FILE:LINE: reason".
class OperatorScriptError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OperatorScriptRow {
  double time_s = 0.0;
  model::JointVector deflection = model::JointVector::Zero();  ///< boom, arm, bucket
};

class OperatorScript {
 public:
  /// Parses `in`, named `source` in messages. Throws OperatorScriptError at the first bad line:
  /// a missing or wrong header, a row without exactly 4 fields, a field that is not a finite
  /// number, a deflection outside [−1, 1], a first row not at 0, a time not after the previous
  /// one or beyond kMaxOperatorScript_s, fewer than two rows, a last row with a deflection.
  [[nodiscard]] static OperatorScript parse(std::istream& in, const std::string& source);
  /// The same for a file. Throws OperatorScriptError also when it cannot be read.
  [[nodiscard]] static OperatorScript read_file(const std::filesystem::path& file);

  /// When the script ends: the last row's time.
  [[nodiscard]] double duration_s() const { return rows_.back().time_s; }
  /// The deflections held at `t_s` (those of the last row at or before it, within 1 ns; zero
  /// before 0 and from the end on).
  [[nodiscard]] model::JointVector deflection_at(double t_s) const;
  [[nodiscard]] const std::vector<OperatorScriptRow>& rows() const { return rows_; }

 private:
  std::vector<OperatorScriptRow> rows_;
  mutable std::size_t cursor_ = 0;
};

}  // namespace excavator::teleop
