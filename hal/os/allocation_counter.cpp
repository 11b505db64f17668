#include "hal/os/allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

// Under AddressSanitizer the sanitizer owns malloc and operator new (replacing them as below
// makes ASan's own allocator and ours fight over every block, and the program crashes at its
// first free). There the count comes from the sanitizer's allocation hook instead, which sees
// the same calls: malloc, calloc, realloc, aligned allocations and every operator new.
#if defined(__SANITIZE_ADDRESS__)
#define EXCAVATOR_COUNT_THROUGH_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define EXCAVATOR_COUNT_THROUGH_ASAN 1
#endif
#endif

namespace {
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace

#if defined(EXCAVATOR_COUNT_THROUGH_ASAN)

// The sanitizer runtime's hook interface (<sanitizer/allocator_interface.h>, which GCC does not
// ship): at most a few hooks per process; returns non-zero once installed.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
void count_allocation(const volatile void* /*block*/, std::size_t /*size*/) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}
void ignore_free(const volatile void* /*block*/) {}

// Installed while the program's static objects are constructed, before main().
const bool g_hook_installed = __sanitizer_install_malloc_and_free_hooks(count_allocation, ignore_free) != 0;
}  // namespace

namespace hal::os {
std::uint64_t heap_allocations() { return g_allocations.load(std::memory_order_relaxed); }
bool heap_allocations_counted() { return g_hook_installed; }
}  // namespace hal::os

#else

// glibc's own allocator entry points: replacing malloc and calling these is the documented way
// to interpose on glibc (they exist on every architecture glibc supports, armhf and aarch64 too).
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* ptr);
}

namespace {
void* counted_malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) { return counted_malloc(size); }
void* calloc(std::size_t count, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(ptr, size);
}
void free(void* ptr) { __libc_free(ptr); }
}

// operator new goes through the counted malloc, so each allocation counts once.
void* operator new(std::size_t size) {
  if (void* p = counted_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size == 0 ? 1 : size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size == 0 ? 1 : size); }
void* operator new(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = __libc_memalign(static_cast<std::size_t>(align), size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return ::operator new(size, align); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }

namespace hal::os {
std::uint64_t heap_allocations() { return g_allocations.load(std::memory_order_relaxed); }
bool heap_allocations_counted() { return true; }
}  // namespace hal::os

#endif  // EXCAVATOR_COUNT_THROUGH_ASAN
