#pragma once
/// @file
/// The time-series CSV of a run: one row per kept plant step (all, or every `every_s` seconds).

#include <cstdio>
#include <memory>
#include <string>

#include "adcs/plant/metrics.h"

namespace adcs::plant {

class TrajectoryCsvWriter {
 public:
  /// Opens `path` and writes the header. every_s = 0 keeps every sample; otherwise one row
  /// per whole multiple of every_s (rounded to plant steps). Throws std::runtime_error naming
  /// the path when it cannot be opened.
  TrajectoryCsvWriter(const std::string& path, double plant_step_s, double every_s);
  ~TrajectoryCsvWriter();
  TrajectoryCsvWriter(const TrajectoryCsvWriter&) = delete;
  TrajectoryCsvWriter& operator=(const TrajectoryCsvWriter&) = delete;

  void Add(const TrajectorySample& s);
  /// The column names, comma separated (units in the names).
  static const char* Header();

 private:
  std::FILE* file_{nullptr};
  std::unique_ptr<char[]> buffer_;
  long keep_every_{1};
  long count_{0};
};

}  // namespace adcs::plant
