#include "hal/os/stop_signal.hpp"

namespace hal::os {

volatile std::sig_atomic_t g_stop_requested = 0;

namespace {
void on_stop_signal(int) { g_stop_requested = 1; }
}  // namespace

void install_stop_signals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

}  // namespace hal::os
