#pragma once
/// A rehearsal of the whole dig before the real loop starts, on scratch copies of the
/// controller's state.
///
/// The first run of any code path costs more than the ones after it: caches and branch
/// predictors are cold and, under an emulator (qemu-user, which translates ARM code block by
/// block the first time it runs), the first control step takes 100-300 ms instead of
/// microseconds. In real time that first step would miss the plant's command timeout and the
/// dig would end in safe hold before it began. So excavator-controller runs the dig once
/// beforehand (runtime.rehearse_before_loop), through the very code the loop runs:
/// run_control_loop's real-time loop, DigControllerApp, DigTask, the control law, and the
/// ControllerLink's encoders and decoders with their E2E checks. The bus is an in-process
/// VirtualBus, the clock is virtual (time moves only when the loop sleeps), and the plant is a
/// stand-in that follows the plan exactly: every subinterval it sends, through a PlantLink,
/// the planned pose at that time (linear between the plan's samples) and no bucket force.
///
/// Nothing of the rehearsal reaches the real dig: the task, the application, the log, the
/// links and the statistics are its own, and the controller it shares is const. Start-up code:
/// allocates (the log, the bus queues), takes a few milliseconds on a PC, never touches the OS.
#include <cstdint>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/desired_trajectory.hpp"
#include "firmware/control/digging_controller.hpp"
#include "hal/io/node_state.hpp"

namespace excavator::program {

/// What the rehearsal did, for controller.json.
struct RehearsalReport {
  bool ran = false;
  /// Loop ticks run (the whole dig: about (hold + plan + hold) x subintervals per sample).
  std::uint64_t ticks = 0;
  /// Commands the rehearsal computed.
  std::uint64_t commands = 0;
  /// The state the rehearsal ended in: `finished` when the plan was followed to its end and
  /// handed over. Any other state says the law faulted against a perfect plant, which the real
  /// dig would too.
  hal::io::ControllerState final_state = hal::io::ControllerState::boot;
};

/// Runs the dig of `plan` once against the stand-in plant, with the loop, timing and runtime
/// settings of `config`. Never fails: a rehearsal that ends elsewhere than `done` says so in
/// its report (and the real loop then meets the same condition and reports it as a fault).
[[nodiscard]] RehearsalReport rehearse_dig(const control::DiggingController& controller,
                                           const control::DesiredTrajectory& plan,
                                           const config::DigConfiguration& config);

}  // namespace excavator::program
