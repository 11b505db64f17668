#pragma once
/// Counts heap allocations made anywhere in the process, so a program can prove that its
/// control loop allocates nothing after initialisation (the count before and after the loop
/// must be equal). Link the `excavator_allocation_counter` object library into the program:
/// it replaces the global operator new family and, on glibc, malloc/calloc/realloc.
#include <cstdint>

namespace hal::os {

/// Allocations since the process started (operator new and the C allocation functions).
std::uint64_t heap_allocations();

/// True when this program really counts (the object library is linked in).
bool heap_allocations_counted();

}  // namespace hal::os
