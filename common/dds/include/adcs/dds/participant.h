#pragma once
/// @file
/// One RAII owner of a process's Fast DDS entities (Fast DDS HelloWorld shape): participant →
/// publisher/subscriber → topics → writers/readers, each null-checked, deleted in reverse, and
/// delete_contained_entities() before the participant itself. Create it on a non-RT thread:
/// Fast DDS threads inherit the scheduling policy of the thread that creates the participant.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "adcs/dds/security_files.h"
#include "adcs/idl/topics.h"

namespace adcs::dds {

namespace fdds = eprosima::fastdds::dds;

/// The DDS partition of satellite `satellite_id`'s endpoints: "satellite-K". Every rig process
/// of satellite K publishes and subscribes in it alone, so endpoints of different satellites
/// never match and one satellite's samples are never even sent to another's processes
/// (deploy/RIG.md "Many satellites"). The key check at the reader stays as the last line of
/// defence against a writer in the partition that sends another satellite's id.
std::string SatellitePartition(std::uint32_t satellite_id);

/// The partition of observers that watch every satellite (the monitor, the recorder): a
/// pattern matching each SatellitePartition. Fast DDS 2.9.1 matches partitions as fnmatch(3)
/// patterns, in both directions (src/cpp/utils/StringMatching.cpp, matchString, called from
/// EDP::valid_matching in src/cpp/rtps/builtin/discovery/endpoint/EDP.cpp), and its access
/// control grants a partition when a permissions <partition> pattern matches it
/// (src/cpp/security/accesscontrol/Permissions.cpp, is_partition_in_criterias).
std::string EverySatellitePartition();

/// Where a participant lives and which profiles it uses.
struct ParticipantOptions {
  /// DDS domain id 0..232 (tests use distinct ids to stay apart).
  std::uint32_t domain_id{0};
  /// Participant profile of the loaded QoS file: the transport (adcs_udp_loopback, adcs_shm,
  /// adcs_udp).
  std::string profile{adcs::idl::qos::kUdpLoopback};
  /// Participant name seen by other participants (e.g. "controller").
  std::string name{"adcs"};
  /// SCHED_FIFO priority for Fast DDS's own threads (receive, events), 1..99; 0 = inherit
  /// the creating thread's policy. They inherit it from the thread that creates the
  /// participant, so the participant is then created on a helper thread with that priority
  /// (keep it below the loop's, so the receive path is real-time but never preempts the
  /// loop). Refused (no privilege): one warning, then created as if 0.
  int thread_priority{0};
  /// DDS Security (deploy/security/README.md): the identity, governance and permissions of
  /// this participant. Empty (the default): security off.
  SecurityFiles security{};
  /// The DDS partition of the participant's publisher and subscriber, hence of all its
  /// endpoints: SatellitePartition(K) for satellite K's processes (EffectiveParticipant sets
  /// it from --satellite), EverySatellitePartition() for an observer of all of them. Empty:
  /// the default partition, which matches no satellite's.
  std::string partition{SatellitePartition(1)};
  /// Further partitions of the same publisher and subscriber: a process that serves several
  /// satellites is in each one's SatellitePartition (common/rigbench's multisat programs).
  std::vector<std::string> more_partitions{};
};

class Participant {
 public:
  /// Creates the participant and one publisher and one subscriber, both in options.partition
  /// and options.more_partitions.
  /// The QoS file must be loaded (LoadQosFile). With options.security set, checks the files
  /// first (CheckSecurityFiles) and creates the participant with Fast DDS's builtin security
  /// plugins. Throws std::runtime_error naming the step that failed, e.g. "participant profile
  /// 'x' not found in the loaded QoS file", or the security file and why it is refused.
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// A writer on `topic` with the data_writer profile `profile`, and its ownership strength
  /// when `ownership_strength` is set (else the profile's). Throws on failure (with security
  /// on, also when the permissions do not grant publishing `topic`).
  fdds::DataWriter* CreateWriter(const fdds::TypeSupport& type, const std::string& topic,
                                 const std::string& profile, fdds::DataWriterListener* listener,
                                 std::optional<std::uint32_t> ownership_strength = std::nullopt);
  /// A reader on `topic` with the data_reader profile `profile`. Throws on failure (with
  /// security on, also when the permissions do not grant subscribing to `topic`).
  fdds::DataReader* CreateReader(const fdds::TypeSupport& type, const std::string& topic,
                                 const std::string& profile, fdds::DataReaderListener* listener);
  /// Deletes one writer/reader (detaching its listener first). Null is ignored.
  void DeleteWriter(fdds::DataWriter* writer) noexcept;
  void DeleteReader(fdds::DataReader* reader) noexcept;

  const ParticipantOptions& options() const { return options_; }
  /// The Fast DDS participant itself, for what this class does not wrap (a benchmark's
  /// ContentFilteredTopic). Entities created on it are deleted with it.
  fdds::DomainParticipant* native() const noexcept { return participant_; }

 private:
  fdds::Topic* TopicFor(const fdds::TypeSupport& type, const std::string& topic);

  ParticipantOptions options_;
  fdds::DomainParticipant* participant_{nullptr};
  fdds::Publisher* publisher_{nullptr};
  fdds::Subscriber* subscriber_{nullptr};
  std::map<std::string, fdds::Topic*> topics_;
};

}  // namespace adcs::dds
