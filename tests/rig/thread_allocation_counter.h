#pragma once
/// @file
/// Per-thread heap allocation counts for one test binary (it replaces global operator new):
/// how many allocations a thread with a given name (pthread_setname_np) has made so far.

namespace adcs::rigtest {

/// Allocations made so far by the live thread named `name`; 0 if it never allocated;
/// -1 if no live thread of that name exists in this process.
long AllocationsOfThread(const char* name);

/// Live threads of this process named `name` (/proc/self/task/*/comm).
int ThreadsNamed(const char* name);

}  // namespace adcs::rigtest
