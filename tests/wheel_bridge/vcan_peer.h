#pragma once
/// @file
/// Outside peers for the vcan tests: can-utils (cansend, candump -L), ip/tc, and the
/// wheel_emulator process, run as real child processes via posix_spawn.

#include <linux/can.h>
#include <sys/types.h>

#include <string>
#include <vector>

namespace adcs::wheel::test {

/// The interface every vcan test uses (with-vcan.sh provides it).
inline constexpr const char* kVcan = "vcan0";

/// Runs argv to completion; returns its exit status (-1 when it could not start).
int Run(const std::vector<std::string>& argv);

/// "cansend vcan0 <id>#<hex>" for a frame; returns cansend's exit status.
int CanSend(const can_frame& frame);

/// A child process, killed (SIGTERM) and reaped when destroyed.
class Child {
 public:
  /// Starts argv with stdout and stderr redirected to `output_path` ("" = inherit).
  Child(const std::vector<std::string>& argv, const std::string& output_path);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  /// Sends SIGTERM (or SIGINT) and waits; returns the exit status (128+signal if killed).
  int Stop(int signal_number);
  /// Waits for the child to exit by itself; returns its exit status.
  int Wait();

 private:
  pid_t pid_{-1};
};

/// One line of "candump -L": (stamp) iface id#data.
struct DumpedFrame {
  double stamp_s{0.0};
  can_frame frame{};
  bool error_frame{false};
};

/// Parses a candump -L log file. Lines that do not parse make the calling test fail.
std::vector<DumpedFrame> ReadCandumpLog(const std::string& path);

/// Marker frames (ids outside the protocol table) that bracket a candump capture.
inline constexpr canid_t kStartMarkerId = 0x7FF;
inline constexpr canid_t kEndMarkerId = 0x7FE;

/// Starts "candump -L vcan0" (line-buffered) writing to path, and returns once it has logged
/// a start marker frame, so no later frame is missed.
class Candump {
 public:
  explicit Candump(const std::string& path);
  /// Waits until candump has logged an end marker (everything before it is in the file),
  /// stops it and returns the logged frames without the markers.
  std::vector<DumpedFrame> Finish();

 private:
  std::string path_;
  Child child_;
};

/// A fresh temporary file path under /tmp with the given suffix.
std::string TempPath(const std::string& suffix);

}  // namespace adcs::wheel::test
