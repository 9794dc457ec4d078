#include "child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace adcs::rigtest {

ChildProcess::ChildProcess(std::vector<std::string> argv, std::string log_path)
    : log_path_(std::move(log_path)) {
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  // Created before the fork, so that Log() can be read as soon as the constructor returns.
  const int out = open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out < 0) throw std::runtime_error("cannot create the log '" + log_path_ + "'");
  pid_ = fork();
  if (pid_ < 0) {
    close(out);
    throw std::runtime_error("fork failed");
  }
  if (pid_ == 0) {
    const int in = open("/dev/null", O_RDONLY);
    if (in >= 0) dup2(in, 0);
    dup2(out, 1);  // dup2 clears O_CLOEXEC on the copies
    dup2(out, 2);
    execv(args[0], args.data());
    _exit(127);
  }
  close(out);
}

ChildProcess::~ChildProcess() {
  if (running()) {
    kill(pid_, SIGKILL);
    Wait(std::chrono::seconds(5));
  }
}

std::optional<int> ChildProcess::Wait(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!status_) {
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      break;
    }
    if (std::chrono::steady_clock::now() >= end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return status_;
}

void ChildProcess::Signal(int sig) const { kill(pid_, sig); }

bool ChildProcess::running() { return !Wait(std::chrono::milliseconds(0)).has_value(); }

std::string ChildProcess::Log() const { return ReadFile(log_path_); }

std::string BinPath(const std::string& name) { return std::string(ADCS_BIN_DIR) + "/" + name; }

std::string SourcePath(const std::string& relative) {
  return std::string(ADCS_SOURCE_DIR) + "/" + relative;
}

std::string FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("adcs_rig_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string RunFolderOf(const std::string& hil_log) {
  const auto at = hil_log.rfind("run folder: ");
  if (at == std::string::npos) return "";
  return hil_log.substr(at + 12, hil_log.find('\n', at) - at - 12);
}

nlohmann::json ComparableMetrics(const std::string& path) {
  nlohmann::json m = nlohmann::json::parse(ReadFile(path));
  m["values"].erase("wall_time_s");
  return {{"values", m["values"]}, {"not_happened", m["not_happened"]}};
}

}  // namespace adcs::rigtest
