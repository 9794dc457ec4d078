#pragma once
/// @file
/// Heap allocations by thread name (pthread_setname_np), for a binary that links
/// adcs_test_alloc (allocation_counter.h: what is counted).

namespace adcs::rigtest {

/// Allocations made so far by the live thread named `name`; 0 if it never allocated;
/// -1 if no live thread of that name exists in this process.
long AllocationsOfThread(const char* name);

/// Live threads of this process named `name` (/proc/self/task/*/comm).
int ThreadsNamed(const char* name);

}  // namespace adcs::rigtest
