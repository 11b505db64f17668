#include "firmware/program/controller_assembly.hpp"

#include <cmath>

#include "firmware/config/config_file.hpp"
#include "firmware/program/stroke_plan.hpp"

namespace excavator::program {

namespace {

std::int64_t nanoseconds(double seconds) { return static_cast<std::int64_t>(std::llround(seconds * 1e9)); }

// Room for every sample the dig logs (the holds and the plan), and some to spare.
std::size_t log_samples(const config::DigConfiguration& config, const control::DesiredTrajectory& plan) {
  return plan.samples() + static_cast<std::size_t>(config.timing.hold_before_dig_samples) +
         static_cast<std::size_t>(config.timing.hold_after_dig_samples) + 16;
}

}  // namespace

ControllerAssembly::ControllerAssembly(const config::DigConfiguration& config, config::Scenario scenario)
    : config_(config), plan_(plan_stroke(config_, scenario)) {
  if (!config::controller_settings(config_.controller, settings_)) {
    throw config::ConfigError("controller", "invalid controller transient specification");
  }
  controller_ = std::make_unique<control::DiggingController>(config_.nominal, settings_);
  task_ = std::make_unique<control::DigTask>(*controller_, *plan_, config_.timing.subintervals_per_sample(),
                                             config_.timing.subinterval_s, config_.timing.hold_before_dig_samples);
  log_storage_.resize(log_samples(config_, *plan_));
  log_ = std::make_unique<app::ControllerLog>(log_storage_);
  app_ = std::make_unique<app::DigControllerApp>(*task_, *log_, config_.timing, config_.runtime,
                                                 config_.nominal.joint_limits);
}

ControllerAssembly::~ControllerAssembly() = default;

app::LoopSettings ControllerAssembly::loop_settings(app::LoopMode mode) const {
  const int per_sample = config_.timing.subintervals_per_sample();
  app::LoopSettings loop;
  loop.mode = mode;
  loop.subinterval_ns = nanoseconds(config_.timing.subinterval_s);
  loop.subintervals_per_sample = per_sample;
  loop.lockstep_reply_timeout_ns = nanoseconds(config_.runtime.lockstep_reply_timeout_s);
  const auto wait_ticks =
      static_cast<std::uint64_t>(std::llround(config_.runtime.plant_wait_timeout_s / config_.timing.subinterval_s));
  loop.max_ticks =
      2 * (static_cast<std::uint64_t>(log_storage_.size()) * static_cast<std::uint64_t>(per_sample) + wait_ticks);
  return loop;
}

}  // namespace excavator::program
