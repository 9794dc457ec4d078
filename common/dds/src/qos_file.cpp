#include "adcs/dds/qos_file.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>

namespace adcs::dds {
namespace fs = std::filesystem;

std::string ResolveQosFile(const std::string& option) {
  if (!option.empty()) return option;
  if (const char* env = std::getenv(kQosEnvVar); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (fs::path dir = exe.parent_path(); !dir.empty() && dir != dir.root_path();
         dir = dir.parent_path()) {
      const fs::path candidate = dir / "deploy" / "qos" / "adcs_qos.xml";
      if (fs::exists(candidate)) return candidate.string();
    }
  }
  throw std::runtime_error(std::string("no QoS profile file: pass --qos <file> or set ") +
                           kQosEnvVar + " (default deploy/qos/adcs_qos.xml above the executable)");
}

void LoadQosFile(const std::string& path) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  const std::string canonical = fs::exists(path) ? fs::canonical(path).string() : path;
  if (loaded.count(canonical) != 0) return;
  if (!fs::is_regular_file(path)) {
    throw std::runtime_error("QoS profile file '" + path + "' does not exist");
  }
  using eprosima::fastdds::dds::DomainParticipantFactory;
  if (DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) !=
      ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("QoS profile file '" + path +
                             "' could not be parsed by Fast DDS (see its log above)");
  }
  loaded.insert(canonical);
  spdlog::debug("loaded QoS profiles from {}", path);
}

}  // namespace adcs::dds
