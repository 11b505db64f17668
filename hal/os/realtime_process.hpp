#pragma once
/// Start-up of a real-time process: lock its memory (mlockall) so no page fault stalls the
/// loop, and optionally run it under SCHED_FIFO. Where the system does not permit either
/// (no CAP_IPC_LOCK/CAP_SYS_NICE, RLIMIT_MEMLOCK, a container), the process carries on and
/// the returned report says why: a warning, never a failure.
#include <string>

namespace hal::os {

struct RealtimeSetupReport {
  bool memory_locked = false;
  bool fifo_scheduling = false;
  std::string warnings;  ///< one line per refused request, empty when all succeeded
};

/// `fifo_priority` 0 keeps the default scheduler; 1..99 requests SCHED_FIFO at that priority.
RealtimeSetupReport prepare_realtime_process(int fifo_priority);

}  // namespace hal::os
