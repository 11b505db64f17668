// Stack high-water mark of a program's main thread, by fill and scan, without changing the
// program: built as a shared library and preloaded (LD_PRELOAD, or qemu-user's -E), it paints
// the stack below its constructor's frame with a pattern before main() runs, and at exit
// scans up from the bottom of the painted region for the first word the program overwrote.
// excavator-controller's control loop runs on the main thread (firmware/linux), so this is the
// control thread's stack. Used by tests/cross/footprint.py.
//
// Result: one line "stack_high_water_bytes N painted_bytes M" appended to the file named by
// STACK_HIGH_WATER_REPORT, or written to stderr. N counts from the constructor's stack
// pointer, i.e. everything main() and what it calls used; the few hundred bytes of the
// loader's and libc's start-up frames above that are not included. N == M means the program
// used at least all of the painted region: the measurement is then a lower bound.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace {

constexpr std::size_t kPaintedBytes = 1024 * 1024;  // far above the controller's need
constexpr std::size_t kGapBytes = 256;              // below the constructor's own frame
constexpr std::uintptr_t kPattern = static_cast<std::uintptr_t>(0x5AA5C33CF00FE11EULL);

std::uintptr_t* painted_top = nullptr;
std::uintptr_t* painted_bottom = nullptr;

// volatile: the compiler must not drop stores to memory the program has not yet used.
[[gnu::noinline]] void paint(volatile std::uintptr_t* bottom, volatile std::uintptr_t* top) {
  for (volatile std::uintptr_t* word = bottom; word < top; ++word) *word = kPattern;
}

[[gnu::constructor]] void paint_stack_below_here() {
  volatile char here = 0;
  const auto top = (reinterpret_cast<std::uintptr_t>(&here) - kGapBytes) & ~std::uintptr_t{63};
  painted_top = reinterpret_cast<std::uintptr_t*>(top);
  painted_bottom = reinterpret_cast<std::uintptr_t*>(top - kPaintedBytes);
  paint(painted_bottom, painted_top);
}

[[gnu::destructor]] void report_high_water() {
  if (painted_top == nullptr) return;
  const std::uintptr_t* word = painted_bottom;
  while (word < painted_top && *word == kPattern) ++word;
  const auto used = static_cast<unsigned long>(reinterpret_cast<std::uintptr_t>(painted_top) -
                                               reinterpret_cast<std::uintptr_t>(word));
  const char* path = std::getenv("STACK_HIGH_WATER_REPORT");
  std::FILE* out = path != nullptr ? std::fopen(path, "a") : nullptr;
  std::fprintf(out != nullptr ? out : stderr, "stack_high_water_bytes %lu painted_bytes %lu\n", used,
               static_cast<unsigned long>(kPaintedBytes));
  if (out != nullptr) std::fclose(out);
}

}  // namespace
