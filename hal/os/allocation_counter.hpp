#pragma once
/// Counts heap allocations made anywhere in the process, so a program can prove that its
/// control loop allocates nothing after initialisation (the count before and after the loop
/// must be equal). Link the `excavator_allocation_counter` object library into the program:
/// it replaces the global operator new family and, on glibc, malloc/calloc/realloc. Built with
/// AddressSanitizer (the debug-sanitize preset) it replaces nothing and counts the same calls
/// through the sanitizer's allocation hook instead, so the zero-allocation tests still measure.
#include <cstdint>

namespace hal::os {

/// Allocations since the process started (operator new and the C allocation functions).
std::uint64_t heap_allocations();

/// True when this program really counts (the object library is linked in and, under
/// AddressSanitizer, its hook was installed).
bool heap_allocations_counted();

}  // namespace hal::os
