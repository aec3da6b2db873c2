// Counts heap allocations in a window, for the "no heap after start-up" tests. A test binary
// gets it with gimbal_count_allocations(<target>) (tests/CMakeLists.txt), which adds
// alloc_counter.cpp and links with -Wl,--wrap for malloc, calloc and realloc (Eigen's
// aligned_malloc calls malloc); alloc_counter.cpp also replaces operator new. Counting is on
// only between start() and stop().
#pragma once

namespace gimbal::testing {

/// Starts counting from zero.
void start_counting_allocations();
/// Stops counting; returns the allocations since start_counting_allocations().
long stop_counting_allocations();

}  // namespace gimbal::testing
