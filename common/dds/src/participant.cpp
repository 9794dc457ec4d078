#include "adcs/dds/participant.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <spdlog/spdlog.h>

#include <pthread.h>
#include <sched.h>

#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

namespace adcs::dds {
namespace {

// DDS Security with Fast DDS's builtin plugins: PKI-DH authentication, Access-Permissions
// access control, AES-GCM-GMAC cryptography; the files as file:// URIs.
void AddSecurityProperties(const SecurityFiles& files, fdds::DomainParticipantQos& qos) {
  const auto uri = [](const std::string& path) {
    return "file://" + std::filesystem::absolute(path).string();
  };
  auto& properties = qos.properties().properties();
  properties.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(files.ca_cert));
  properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(files.cert));
  properties.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(files.key));
  properties.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca",
                          uri(files.ca_cert));
  properties.emplace_back("dds.sec.access.builtin.Access-Permissions.governance",
                          uri(files.governance));
  properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions",
                          uri(files.permissions));
  properties.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// Access control refuses an endpoint the permissions do not grant with a null entity only.
std::string PermissionsHint(const SecurityFiles& security, const char* action) {
  return security.enabled() ? std::string("; with DDS Security, does ") + security.permissions +
                                  " grant " + action + " it?"
                            : std::string();
}

// The partitions' common prefix: SatellitePartition and EverySatellitePartition.
constexpr char kSatellitePartitionPrefix[] = "satellite-";

}  // namespace

std::string SatellitePartition(std::uint32_t satellite_id) {
  return kSatellitePartitionPrefix + std::to_string(satellite_id);
}

std::string EverySatellitePartition() { return std::string(kSatellitePartitionPrefix) + "*"; }

Participant::Participant(const ParticipantOptions& options) : options_(options) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("participant profile '" + options.profile +
                             "' not found in the loaded QoS file");
  }
  qos.name(options.name);
  if (options.security.enabled()) {
    CheckSecurityFiles(options.security);
    AddSecurityProperties(options.security, qos);
  }
  if (options.thread_priority > 0) {
    // Fast DDS's threads inherit the scheduling of the thread that creates the participant.
    std::thread creator([&] {
      sched_param param{};
      param.sched_priority = options.thread_priority;
      const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
      if (err != 0) {
        spdlog::warn("Fast DDS threads at SCHED_FIFO {} refused: {}. They run SCHED_OTHER.",
                     options.thread_priority, std::strerror(err));
      }
      participant_ = factory->create_participant(options.domain_id, qos);
    });
    creator.join();
  } else {
    participant_ = factory->create_participant(options.domain_id, qos);
  }
  if (participant_ == nullptr) {
    throw std::runtime_error("could not create the DDS participant on domain " +
                             std::to_string(options.domain_id) + " with profile '" +
                             options.profile + "'" +
                             (options.security.enabled()
                                  ? " and DDS Security (Fast DDS's log above says why)"
                                  : ""));
  }
  fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
  fdds::SubscriberQos subscriber_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  if (!options.partition.empty()) {
    publisher_qos.partition().push_back(options.partition.c_str());
    subscriber_qos.partition().push_back(options.partition.c_str());
  }
  for (const std::string& partition : options.more_partitions) {
    publisher_qos.partition().push_back(partition.c_str());
    subscriber_qos.partition().push_back(partition.c_str());
  }
  publisher_ = participant_->create_publisher(publisher_qos);
  subscriber_ = participant_->create_subscriber(subscriber_qos);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw std::runtime_error("could not create the DDS publisher/subscriber");
  }
}

Participant::~Participant() {
  // Reverse order of creation; delete_contained_entities() catches anything left.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::TopicFor(const fdds::TypeSupport& type, const std::string& topic) {
  if (const auto it = topics_.find(topic); it != topics_.end()) return it->second;
  fdds::TypeSupport copy = type;
  if (copy.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("could not register type '" + copy.get_type_name() + "'");
  }
  fdds::Topic* created =
      participant_->create_topic(topic, copy.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (created == nullptr) throw std::runtime_error("could not create topic '" + topic + "'");
  topics_.emplace(topic, created);
  return created;
}

fdds::DataWriter* Participant::CreateWriter(const fdds::TypeSupport& type, const std::string& topic,
                                            const std::string& profile,
                                            fdds::DataWriterListener* listener,
                                            std::optional<std::uint32_t> ownership_strength) {
  fdds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("data_writer profile '" + profile +
                             "' not found in the loaded QoS file");
  }
  if (ownership_strength) qos.ownership_strength().value = *ownership_strength;
  fdds::DataWriter* writer =
      publisher_->create_datawriter(TopicFor(type, topic), qos, listener, fdds::StatusMask::all());
  if (writer == nullptr) {
    throw std::runtime_error("could not create writer on '" + topic + "' (profile " + profile +
                             ")" + PermissionsHint(options_.security, "publishing"));
  }
  return writer;
}

fdds::DataReader* Participant::CreateReader(const fdds::TypeSupport& type, const std::string& topic,
                                            const std::string& profile,
                                            fdds::DataReaderListener* listener) {
  fdds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("data_reader profile '" + profile +
                             "' not found in the loaded QoS file");
  }
  fdds::DataReader* reader =
      subscriber_->create_datareader(TopicFor(type, topic), qos, listener, fdds::StatusMask::all());
  if (reader == nullptr) {
    throw std::runtime_error("could not create reader on '" + topic + "' (profile " + profile +
                             ")" + PermissionsHint(options_.security, "subscribing to"));
  }
  return reader;
}

void Participant::DeleteWriter(fdds::DataWriter* writer) noexcept {
  if (writer == nullptr) return;
  writer->set_listener(nullptr);
  publisher_->delete_datawriter(writer);
}

void Participant::DeleteReader(fdds::DataReader* reader) noexcept {
  if (reader == nullptr) return;
  reader->set_listener(nullptr);
  subscriber_->delete_datareader(reader);
}

}  // namespace adcs::dds
