#pragma once
/// @file
/// Counts what a hot path must not do. Linking adcs_test_alloc replaces, in the test binary,
/// the global operator new and (outside sanitizer builds, whose runtimes own them) malloc,
/// calloc, realloc, the aligned allocators and pthread_mutex_lock/trylock, which std::mutex,
/// spdlog's sinks and Fast DDS all go through. Each call is counted for the calling thread.

namespace adcs::test_support {

/// True where malloc & co. and mutex locks are counted; operator new is counted everywhere.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kCountsMallocAndLocks = false;
#else
inline constexpr bool kCountsMallocAndLocks = true;
#endif

/// Heap allocations of any thread while at least one counter is alive; count() is the number
/// seen since construction.
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  long count() const;

 private:
  long start_;
};

/// What the calling thread has done since construction: heap allocations and mutex locks.
class ThisThreadCounter {
 public:
  ThisThreadCounter();
  long allocations() const;
  long mutex_locks() const;

 private:
  long allocations_start_;
  long locks_start_;
};

}  // namespace adcs::test_support
