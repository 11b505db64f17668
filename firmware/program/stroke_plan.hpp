#pragma once
/// The planned stroke as every host program builds it at start-up (excavator-sim, the two bus
/// programs, the HIL report): one place for the call and for the message when it fails.
/// Start-up code: allocates the ~0.5 MB table on the heap, throws.
#include <memory>
#include <stdexcept>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/desired_trajectory.hpp"

namespace excavator::program {

/// A configuration the firmware refuses at initialisation (e.g. an unreachable plan).
class SetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The stroke of `scenario` planned on the nominal model. Throws SetupError naming the failed
/// sample, the joint and the keys to check.
[[nodiscard]] std::unique_ptr<control::DesiredTrajectory> plan_stroke(const config::DigConfiguration& config,
                                                                      config::Scenario scenario);

}  // namespace excavator::program
