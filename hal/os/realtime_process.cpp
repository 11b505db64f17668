#include "hal/os/realtime_process.hpp"

#include <cerrno>
#include <cstring>
#include <sched.h>
#include <sys/mman.h>

namespace hal::os {

RealtimeSetupReport prepare_realtime_process(int fifo_priority) {
  RealtimeSetupReport report;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    report.memory_locked = true;
  } else {
    report.warnings +=
        std::string("mlockall failed (") + std::strerror(errno) + "): pages may be swapped out and stall the loop\n";
  }
  if (fifo_priority > 0) {
    sched_param param{};
    param.sched_priority = fifo_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) == 0) {
      report.fifo_scheduling = true;
    } else {
      report.warnings += std::string("SCHED_FIFO priority ") + std::to_string(fifo_priority) + " refused (" +
                         std::strerror(errno) + "): running under the default scheduler\n";
    }
  }
  return report;
}

}  // namespace hal::os
