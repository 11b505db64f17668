#pragma once
/// SIGINT and SIGTERM as a stop request: the handler only sets a flag, and a node's loop reads
/// it once per tick (an orderly stop: the loop ends at a tick boundary, logs are written, the
/// exit code says so). Async-signal-safe: the handler touches nothing but the flag.
#include <csignal>

namespace hal::os {

/// Set to 1 by SIGINT or SIGTERM once install_stop_signals() ran.
extern volatile std::sig_atomic_t g_stop_requested;

/// Installs the handlers for SIGINT and SIGTERM. Call once at start-up.
void install_stop_signals();

}  // namespace hal::os
