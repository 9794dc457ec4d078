#pragma once
/// @file
/// A real child process for the rig tests: fork/exec with stdin from /dev/null and
/// stdout+stderr into a log file; wait with a timeout; signal; read the log.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace adcs::rigtest {

class ChildProcess {
 public:
  /// Starts argv[0] with argv (a path, not searched in PATH). Throws std::runtime_error.
  ChildProcess(std::vector<std::string> argv, std::string log_path);
  /// Kills (SIGKILL) and reaps a child that is still running.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// The exit code (128 + signal when killed by one), or nothing if still running at timeout.
  std::optional<int> Wait(std::chrono::milliseconds timeout);
  void Signal(int sig) const;
  bool running();
  std::string Log() const;
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_{-1};
  std::string log_path_;
  std::optional<int> status_;
};

/// The rig executables and sources.
std::string BinPath(const std::string& name);
std::string SourcePath(const std::string& relative);

/// A fresh empty folder under the test temp dir.
std::string FreshDir(const std::string& name);

/// Reads a file; throws with the path when it cannot.
std::string ReadFile(const std::string& path);

/// The run folder deploy/hil names last in its output ("run folder: DIR"); empty if none.
std::string RunFolderOf(const std::string& hil_log);

/// A metrics JSON without what may differ between two runs of the same arithmetic (wall time).
nlohmann::json ComparableMetrics(const std::string& path);

}  // namespace adcs::rigtest
