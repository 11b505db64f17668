// Preloaded into the ARM excavator-controller when it runs under qemu-user against vcan0
// (tools/hil/cross-controller-bin); never part of a target build.
//
// qemu-user 7.2 (Debian 12) translates neither setsockopt(SOL_CAN_RAW, ...) nor the socket
// options SO_TIMESTAMPNS and SO_RXQ_OVFL for the guest: it answers ENOPROTOOPT, and
// SocketCanBus rightly refuses a socket it could not configure (hal/can/linux/
// socket_can_bus.cpp). This makes exactly those refusals succeed without effect, so the socket
// keeps the kernel's defaults:
//   - no kernel ID filter: SocketCanBus checks every identifier against its own filter too;
//   - loopback on and own frames not received, which is what the controller asks for anyway;
//   - no error frames (vcan has none);
//   - no receive timestamps: SocketCanBus then stamps a frame with the clock when it reads it;
//   - no kernel drop counter: drops, if any, go uncounted.
// On the sandbox's vcan0, where the only other nodes are the plant and the bus recorder, the
// controller receives the same frames, and its lockstep run does not depend on timestamps:
// tests/cross/cross_hil_dig.py proves it, the ARM controller's lockstep dig over the bus equals
// the host's bit for bit. Any other failure, and any call qemu does translate, is untouched.
#include <cerrno>
#include <dlfcn.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <sys/socket.h>

namespace {
using SetsockoptFunction = int (*)(int, int, int, const void*, socklen_t);
}  // namespace

extern "C" int setsockopt(int fd, int level, int option, const void* value, socklen_t length) noexcept {
  static const auto next = reinterpret_cast<SetsockoptFunction>(dlsym(RTLD_NEXT, "setsockopt"));
  if (next == nullptr) {
    errno = ENOSYS;
    return -1;
  }
  const int result = next(fd, level, option, value, length);
  const bool untranslated =
      level == SOL_CAN_RAW || (level == SOL_SOCKET && (option == SO_TIMESTAMPNS || option == SO_RXQ_OVFL));
  if (result < 0 && errno == ENOPROTOOPT && untranslated) {
    errno = 0;
    return 0;
  }
  return result;
}
