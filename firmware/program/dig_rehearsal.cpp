#include "firmware/program/dig_rehearsal.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "firmware/app/control_loop.hpp"
#include "firmware/app/controller_log.hpp"
#include "firmware/app/dig_controller_app.hpp"
#include "firmware/app/loop_statistics.hpp"
#include "firmware/control/dig_task.hpp"
#include "hal/can/virtual_bus.hpp"
#include "hal/link/controller_link.hpp"
#include "hal/link/plant_link.hpp"

namespace excavator::program {

namespace {

// Both queues hold far more than one subinterval's frames (3 sensor frames and a status one
// way; a command, a status and SYNCs the other), so nothing is lost between two drains.
constexpr std::size_t kQueueFrames = 256;

/// The stand-in plant's own clock: the link reads it only in wait_for_input(), which the
/// stand-in never calls (it sends and drains).
class StoppedClock final : public hal::io::LoopClock {
 public:
  std::int64_t now_ns() override { return 0; }
  void sleep_until(std::int64_t /*t_ns*/) override {}
  void yield() override {}
};

/// The rehearsal's clock and plant in one: time moves only when the loop sleeps, and each
/// subinterval boundary it passes makes the stand-in plant publish that subinterval's
/// sensor set, as a real plant's sensors would appear while the controller sleeps. It answers
/// the controller's hand-over (`finished`) with `locked`, as excavator-plant does.
class RehearsalStage final : public hal::io::LoopClock {
 public:
  RehearsalStage(const control::DesiredTrajectory& plan, const config::DigConfiguration& config,
                 hal::link::PlantLink& plant)
      : plan_(plan),
        plant_(plant),
        subinterval_ns_(std::llround(config.timing.subinterval_s * 1e9)),
        subinterval_s_(config.timing.subinterval_s),
        hold_s_(config.timing.hold_before_dig_samples * config.timing.sample_period_s),
        status_every_(std::max<std::int64_t>(1, std::llround(config.runtime.status_period_s / subinterval_s_))) {}

  std::int64_t now_ns() override { return now_ns_; }

  void sleep_until(std::int64_t t_ns) override {
    if (t_ns <= now_ns_) return;
    now_ns_ = t_ns;
    const std::int64_t reached = now_ns_ / subinterval_ns_;
    for (; published_ <= reached; ++published_) publish(published_);
    hal::io::PlantInputs inputs;
    plant_.drain(inputs);  // the commands move nothing: the stand-in follows the plan
    if (!locked_ && inputs.controller_status_seen && inputs.controller_state == hal::io::ControllerState::finished) {
      locked_ = true;  // the hand-over, answered like the plant does
      status_due_ = true;
    }
  }

  void yield() override {}

 private:
  /// The planned pose at the plant's subinterval `k`: the start pose during the hold, then
  /// linear between the plan's samples (so the joint rates the task differentiates are the
  /// plan's, and no command saturates), the end pose after the plan.
  [[nodiscard]] model::JointVector planned_pose_rad(std::int64_t k) const {
    const double plan_time_s = static_cast<double>(k) * subinterval_s_ - hold_s_;
    if (plan_time_s <= 0.0) return plan_.at(0).theta_rad;
    const double position = plan_time_s / plan_.sample_period_s();
    const auto sample = static_cast<std::size_t>(position);
    const double fraction = position - static_cast<double>(sample);
    return (1.0 - fraction) * plan_.at(sample).theta_rad + fraction * plan_.at(sample + 1).theta_rad;
  }

  void publish(std::int64_t k) {
    if (status_due_ || k % status_every_ == 0) {
      const hal::io::PlantState state = locked_ ? hal::io::PlantState::locked : hal::io::PlantState::running;
      plant_.send_status({state, hal::io::FaultCode::none, 0, 0, 0});
      status_due_ = false;
    }
    hal::io::SensorReading reading;
    reading.theta_rad = planned_pose_rad(k);
    plant_.send_sensors(reading, static_cast<std::uint64_t>(k));
    plant_.flush();
  }

  const control::DesiredTrajectory& plan_;
  hal::link::PlantLink& plant_;
  std::int64_t subinterval_ns_;
  double subinterval_s_;
  double hold_s_;
  std::int64_t status_every_;
  std::int64_t now_ns_ = 0;
  std::int64_t published_ = 0;
  bool locked_ = false;
  bool status_due_ = false;
};

}  // namespace

RehearsalReport rehearse_dig(const control::DiggingController& controller, const control::DesiredTrajectory& plan,
                             const config::DigConfiguration& config) {
  const int per_sample = config.timing.subintervals_per_sample();
  control::DigTask task(controller, plan, per_sample, config.timing.subinterval_s,
                        config.timing.hold_before_dig_samples);
  const std::size_t samples = plan.samples() + static_cast<std::size_t>(config.timing.hold_before_dig_samples) +
                              static_cast<std::size_t>(config.timing.hold_after_dig_samples) + 16;
  std::vector<app::ControllerSampleRecord> log_storage(samples);
  app::ControllerLog log(log_storage);
  app::DigControllerApp app(task, log, config.timing, config.runtime, config.nominal.joint_limits);

  hal::can::VirtualBus bus;
  hal::can::VirtualBusEndpoint controller_end(bus, hal::can::IdFilter::all(), kQueueFrames);
  hal::can::VirtualBusEndpoint plant_end(bus, hal::can::IdFilter::all(), kQueueFrames);
  StoppedClock plant_clock;
  hal::link::PlantLink plant(plant_end, plant_clock);
  RehearsalStage stage(plan, config, plant);
  hal::link::ControllerLink link(controller_end, stage);

  app::LoopSettings loop;
  loop.mode = app::LoopMode::realtime;
  loop.subinterval_ns = std::llround(config.timing.subinterval_s * 1e9);
  loop.subintervals_per_sample = per_sample;
  loop.max_ticks = 2 * static_cast<std::uint64_t>(samples) * static_cast<std::uint64_t>(per_sample);
  app::LoopStatistics stats;
  app.start();
  RehearsalReport report;
  report.ran = true;
  report.ticks = app::run_control_loop(loop, stage, link, app, stats);
  report.commands = log.records().size() + log.dropped();
  report.final_state = app.state();
  return report;
}

}  // namespace excavator::program
