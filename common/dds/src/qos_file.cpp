#include "adcs/dds/qos_file.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>

#include "adcs/dds/endpoints.h"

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

void CheckDeadlines(const std::string& path, std::span<const char* const> profiles,
                    std::int64_t control_period_ns) {
  using eprosima::fastrtps::xmlparser::XMLP_ret;
  using eprosima::fastrtps::xmlparser::XMLProfileManager;
  for (const char* name : profiles) {
    eprosima::fastrtps::PublisherAttributes writer;
    eprosima::fastrtps::SubscriberAttributes reader;
    eprosima::fastrtps::Duration_t deadline;
    if (XMLProfileManager::fillPublisherAttributes(name, writer, false) == XMLP_ret::XML_OK) {
      deadline = writer.qos.m_deadline.period;
    } else if (XMLProfileManager::fillSubscriberAttributes(name, reader, false) ==
               XMLP_ret::XML_OK) {
      deadline = reader.qos.m_deadline.period;
    } else {
      throw std::runtime_error(fmt::format("{}: profile '{}' not found (the rig needs it)", path, name));
    }
    if (deadline == eprosima::fastrtps::c_TimeInfinite) continue;
    const std::int64_t deadline_ns = DurationNs(deadline);
    if (deadline_ns < 2 * control_period_ns) {
      throw std::runtime_error(fmt::format(
          "{}: profile '{}': deadline {:g} ms is less than two control periods (2 x {:g} ms); "
          "a deadline this close to the period misses spuriously",
          path, name, static_cast<double>(deadline_ns) * 1e-6,
          static_cast<double>(control_period_ns) * 1e-6));
    }
  }
}

}  // namespace adcs::dds
