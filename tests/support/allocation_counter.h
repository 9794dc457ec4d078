#pragma once
/// @file
/// Counts heap allocations made through global operator new while armed. Linking
/// adcs_test_alloc replaces the global operator new/delete of the test binary.

namespace adcs::test_support {

/// Arms the counter for its lifetime; count() is the allocations seen since construction.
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

}  // namespace adcs::test_support
