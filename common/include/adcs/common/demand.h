#pragma once
/// @file
/// ADCS_DEMAND: an invariant the code itself guarantees (Drake's DRAKE_DEMAND). Always armed;
/// aborts with the condition, file and line when it fails. Caller mistakes throw instead.

#include <cstdio>
#include <cstdlib>

#define ADCS_DEMAND(condition)                                                         \
  do {                                                                                 \
    if (!(condition)) {                                                                \
      std::fprintf(stderr, "ADCS_DEMAND failed: %s at %s:%d\n", #condition, __FILE__, \
                   __LINE__);                                                          \
      std::abort();                                                                    \
    }                                                                                  \
  } while (false)
