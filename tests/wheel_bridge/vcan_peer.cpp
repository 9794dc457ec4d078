#include "vcan_peer.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace adcs::wheel::test {
namespace {

pid_t Spawn(const std::vector<std::string>& argv, const std::string& output_path) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!output_path.empty()) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, output_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  }
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

int Reap(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

}  // namespace

int Run(const std::vector<std::string>& argv) {
  const pid_t pid = Spawn(argv, "");
  return pid < 0 ? -1 : Reap(pid);
}

int CanSend(const can_frame& frame) {
  char id[16];
  std::snprintf(id, sizeof(id), "%03X#", frame.can_id & CAN_SFF_MASK);
  std::string text = id;
  for (int i = 0; i < frame.len; ++i) {
    char byte[3];
    std::snprintf(byte, sizeof(byte), "%02X", frame.data[i]);
    text += byte;
  }
  return Run({"cansend", kVcan, text});
}

Child::Child(const std::vector<std::string>& argv, const std::string& output_path)
    : pid_(Spawn(argv, output_path)) {
  EXPECT_GT(pid_, 0) << "cannot start " << argv[0];
}

Child::~Child() {
  if (pid_ > 0) Stop(SIGTERM);
}

int Child::Stop(int signal_number) {
  if (pid_ <= 0) return -1;
  kill(pid_, signal_number);
  return Wait();
}

int Child::Wait() {
  if (pid_ <= 0) return -1;
  const int status = Reap(pid_);
  pid_ = -1;
  return status;
}

std::vector<DumpedFrame> ReadCandumpLog(const std::string& path) {
  std::ifstream in(path);
  std::vector<DumpedFrame> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    DumpedFrame d{};
    char iface[32] = {};
    char body[128] = {};
    if (std::sscanf(line.c_str(), "(%lf) %31s %127s", &d.stamp_s, iface, body) != 3) {
      ADD_FAILURE() << "unparsed candump line: " << line;
      continue;
    }
    const std::string frame_text = body;
    const auto hash = frame_text.find('#');
    if (hash == std::string::npos) {
      ADD_FAILURE() << "unparsed candump frame: " << line;
      continue;
    }
    const unsigned long id = std::stoul(frame_text.substr(0, hash), nullptr, 16);
    d.frame.can_id = static_cast<canid_t>(id);
    d.error_frame = (id & CAN_ERR_FLAG) != 0 && hash == 8;
    const std::string hex = frame_text.substr(hash + 1);
    d.frame.len = static_cast<std::uint8_t>(hex.size() / 2);
    for (std::size_t i = 0; i + 1 < hex.size() && i / 2 < 8; i += 2) {
      d.frame.data[i / 2] = static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16));
    }
    out.push_back(d);
  }
  return out;
}

namespace {

// Sends the marker frame until candump has logged it (it is listening and flushing), for up
// to 10 s. True when seen.
bool SendMarkerUntilLogged(const std::string& path, canid_t marker) {
  can_frame f{};
  f.can_id = marker;
  f.len = 0;
  for (int attempt = 0; attempt < 100; ++attempt) {
    CanSend(f);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (const auto& d : ReadCandumpLog(path)) {
      if (d.frame.can_id == marker) return true;
    }
  }
  return false;
}

}  // namespace

Candump::Candump(const std::string& path)
    : path_(path), child_({"stdbuf", "-oL", "candump", "-L", kVcan}, path) {
  EXPECT_TRUE(SendMarkerUntilLogged(path_, kStartMarkerId)) << "candump did not start";
}

std::vector<DumpedFrame> Candump::Finish() {
  EXPECT_TRUE(SendMarkerUntilLogged(path_, kEndMarkerId)) << "candump stopped logging";
  child_.Stop(SIGINT);
  std::vector<DumpedFrame> frames;
  for (const auto& d : ReadCandumpLog(path_)) {
    if (d.frame.can_id != kStartMarkerId && d.frame.can_id != kEndMarkerId) frames.push_back(d);
  }
  return frames;
}

std::string TempPath(const std::string& suffix) {
  static int n = 0;
  return "/tmp/adcs_vcan_" + std::to_string(getpid()) + "_" + std::to_string(n++) + suffix;
}

}  // namespace adcs::wheel::test
