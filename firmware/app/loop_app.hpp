#pragma once
/// What the controller's loop (control_loop.hpp) needs of the firmware it paces: the node's
/// state for the lockstep hand-over rules, one tick at a time, the status frame, and the
/// orderly stop. DigControllerApp (the automatic dig) and the operator-assist application of
/// excavator-teleop both run behind it, so both speak the controller's protocol through the
/// same loop and link (docs/RUNTIME.md, docs/TEACH_AND_REPEAT.md).
///
/// A view of the application, made by LoopApp::of(app) for any class with these members (the
/// concept LoopApplication): a pointer to it and one function pointer per call. Not a virtual
/// interface: the firmware library stays free of RTTI and the C++ runtime's type information
/// (tests/architecture's firmware_library_is_os_free), and the cost is the same indirect call.
///
/// Every call: O(1), no allocation, no OS call (the loop's own contract). The view keeps a
/// pointer: the application must outlive it.
#include <concepts>
#include <cstdint>

#include "firmware/app/dig_controller_app.hpp"

namespace excavator::app {

template <typename App>
concept LoopApplication = requires(App& app, const App& constant, std::uint64_t tick, const SensorSnapshot& sensors,
                                   std::int64_t now_ns, bool catching_up) {
  { constant.state() } -> std::same_as<ControllerState>;
  { constant.finished() } -> std::same_as<bool>;
  app.request_stop();
  { app.on_tick(tick, sensors, now_ns, catching_up) } -> std::same_as<TickActions>;
  app.on_command_sent(now_ns);
  { constant.status(tick) } -> std::same_as<ControllerStatusReport>;
};

class LoopApp {
 public:
  /// The view of `app`, which must outlive it.
  template <LoopApplication App>
  [[nodiscard]] static LoopApp of(App& app) {
    LoopApp view;
    view.self_ = &app;
    view.state_ = [](const void* self) { return static_cast<const App*>(self)->state(); };
    view.finished_ = [](const void* self) { return static_cast<const App*>(self)->finished(); };
    view.request_stop_ = [](void* self) { static_cast<App*>(self)->request_stop(); };
    view.on_tick_ = [](void* self, std::uint64_t tick, const SensorSnapshot& sensors, std::int64_t now_ns,
                       bool catching_up) {
      return static_cast<App*>(self)->on_tick(tick, sensors, now_ns, catching_up);
    };
    view.on_command_sent_ = [](void* self, std::int64_t now_ns) { static_cast<App*>(self)->on_command_sent(now_ns); };
    view.status_ = [](const void* self, std::uint64_t overruns) {
      return static_cast<const App*>(self)->status(overruns);
    };
    return view;
  }

  /// The state the node reports; hold, dig, done and finished count as active in lockstep.
  [[nodiscard]] ControllerState state() const { return state_(self_); }
  /// True when the loop should end.
  [[nodiscard]] bool finished() const { return finished_(self_); }
  /// An orderly stop: latched at the next on_tick(). Idempotent.
  void request_stop() const { request_stop_(self_); }
  /// Runs tick `tick` with its sensor snapshot (see DigControllerApp::on_tick).
  [[nodiscard]] TickActions on_tick(std::uint64_t tick, const SensorSnapshot& sensors, std::int64_t now_ns,
                                    bool catching_up) const {
    return on_tick_(self_, tick, sensors, now_ns, catching_up);
  }
  /// Called once the command of a sample tick is on the bus.
  void on_command_sent(std::int64_t now_ns) const { on_command_sent_(self_, now_ns); }
  /// The status frame's content now.
  [[nodiscard]] ControllerStatusReport status(std::uint64_t cycle_overruns) const {
    return status_(self_, cycle_overruns);
  }

 private:
  LoopApp() = default;
  void* self_ = nullptr;
  ControllerState (*state_)(const void*) = nullptr;
  bool (*finished_)(const void*) = nullptr;
  void (*request_stop_)(void*) = nullptr;
  TickActions (*on_tick_)(void*, std::uint64_t, const SensorSnapshot&, std::int64_t, bool) = nullptr;
  void (*on_command_sent_)(void*, std::int64_t) = nullptr;
  ControllerStatusReport (*status_)(const void*, std::uint64_t) = nullptr;
};

}  // namespace excavator::app
