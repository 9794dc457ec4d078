// adcs_key_filter_bench: what it costs a reader to take only its own satellite's samples of
// adcs/attitude, keyed by satellite_id, with N satellites on one domain (issue #15, "Keys at
// work"); deploy/bench/key-filter.sh runs it and prints the table.
//   --role writer: publishes adcs::msg::Attitude for --ids at --rate-hz with the rig's
//     rt_sensor_writer profile, one DataWriter per satellite (as one plant_sim each), until
//     SIGTERM. --lease infinite overrides the profile's liveliness lease (Fast DDS 2.9.1
//     filters on the writer side only for a writer with an infinite lease; the filtered reader
//     then needs one too, or the writer's offer is incompatible with its 1 s request).
//   --role reader: one reader for satellite 1 with the rig's rt_sensor_reader profile, in
//     --mode plain (the rig's dds::Reader following satellite 1, every sample through Admit) or
//     filter (a ContentFilteredTopic "satellite_id = %0" with %0 = 1, the same Admit). Waits for
//     --satellites writers, then measures --seconds and prints one JSON line: the process's CPU
//     time, samples delivered and admitted, UDP datagrams received in the network namespace
//     (/proc/net/snmp; the script gives each trial its own namespace), deadline misses of
//     satellite 1 and of the others.
#include <CLI/CLI.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <atomic>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "adcs/common/cli_parse.h"
#include "adcs/dds/endpoints.h"
#include "adcs/dds/qos_file.h"
#include "adcs/dds/sample_check.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/clock.h"
#include "adcs/rt/stop_signal.h"
#include "attitudeTypeObject.h"

namespace {

namespace fdds = adcs::dds::fdds;
constexpr std::uint32_t kFollowed = 1;

// UDP datagrams received so far in this network namespace (Udp: InDatagrams).
std::uint64_t UdpInDatagrams() {
  std::ifstream snmp("/proc/net/snmp");
  std::string line;
  bool header_seen = false;
  while (std::getline(snmp, line)) {
    if (line.rfind("Udp: ", 0) != 0) continue;
    if (!header_seen) {
      header_seen = true;  // the names; the next Udp: line holds the values
      continue;
    }
    std::istringstream values(line.substr(5));
    std::uint64_t in_datagrams = 0;
    values >> in_datagrams;
    return in_datagrams;
  }
  throw std::runtime_error("/proc/net/snmp: no Udp: values");
}

// User + system CPU time of the whole process (every Fast DDS thread) [ns].
std::int64_t ProcessCpuNs() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto ns = [](const timeval& t) {
    return static_cast<std::int64_t>(t.tv_sec) * adcs::rt::kNsPerSecond + t.tv_usec * 1000;
  };
  return ns(usage.ru_utime) + ns(usage.ru_stime);
}

// The counts both reader modes keep, written by the listener thread.
struct Counts {
  std::atomic<std::uint64_t> delivered{0};
  std::atomic<std::uint64_t> admitted{0};
};

// Mode filter: a reader of the ContentFilteredTopic, with dds::Reader's listener steps (take
// every sample, Admit it) and its deadline accounting (followed instance or another's).
class FilteredReader {
 public:
  FilteredReader(adcs::dds::Participant& participant, Counts& counts, bool infinite_lease)
      : counts_(counts), followed_(adcs::dds::SatelliteInstance<adcs::msg::AttitudePubSubType>(kFollowed, false)),
        followed_protected_(adcs::dds::SatelliteInstance<adcs::msg::AttitudePubSubType>(kFollowed, true)) {
    fdds::DomainParticipant* dp = participant.native();
    fdds::TypeSupport type(new adcs::msg::AttitudePubSubType());
    if (type.register_type(dp) != ReturnCode_t::RETCODE_OK) throw std::runtime_error("register_type");
    topic_ = dp->create_topic(adcs::idl::kAttitudeTopic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (topic_ == nullptr) throw std::runtime_error("could not create topic adcs/attitude");
    filtered_ = dp->create_contentfilteredtopic(std::string(adcs::idl::kAttitudeTopic) + "/satellite_1",
                                                topic_, "satellite_id = %0", {std::to_string(kFollowed)});
    if (filtered_ == nullptr) {
      throw std::runtime_error("could not create the ContentFilteredTopic 'satellite_id = %0' (Fast DDS's log says why)");
    }
    fdds::SubscriberQos subscriber_qos = fdds::SUBSCRIBER_QOS_DEFAULT;  // the writers' partition
    subscriber_qos.partition().push_back(participant.options().partition.c_str());
    subscriber_ = dp->create_subscriber(subscriber_qos);
    fdds::DataReaderQos qos;
    if (subscriber_->get_datareader_qos_from_profile(adcs::idl::qos::kRtSensorReader, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("data_reader profile rt_sensor_reader not found");
    }
    if (infinite_lease) qos.liveliness().lease_duration = eprosima::fastrtps::c_TimeInfinite;
    reader_ = subscriber_->create_datareader(filtered_, qos, &listener_, fdds::StatusMask::all());
    if (reader_ == nullptr) throw std::runtime_error("could not create the filtered reader (permissions?)");
  }
  // The reader goes first: its listener is a member, and a callback after it (a deadline, a
  // writer leaving) would use freed memory. The rest goes with the participant.
  ~FilteredReader() {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      subscriber_->delete_datareader(reader_);
    }
  }
  FilteredReader(const FilteredReader&) = delete;
  FilteredReader& operator=(const FilteredReader&) = delete;
  int matched() const { return listener_.matched.load(); }
  std::uint64_t deadline_misses() const { return listener_.misses.load(); }
  std::uint64_t foreign_misses() const { return listener_.foreign_misses.load(); }

 private:
  struct Listener : fdds::DataReaderListener {
    explicit Listener(FilteredReader& r) : owner(r) {}
    void on_data_available(fdds::DataReader* reader) override {
      fdds::SampleInfo info;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data || info.instance_state != fdds::ALIVE_INSTANCE_STATE) continue;
        owner.counts_.delivered.fetch_add(1, std::memory_order_relaxed);
        if (adcs::dds::Admit(sample, info, kFollowed, owner.gate_, owner.faults_)) {
          owner.counts_.admitted.fetch_add(1, std::memory_order_relaxed);
        }
      }
    }
    void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
      matched.store(s.current_count);
    }
    void on_requested_deadline_missed(fdds::DataReader*,
                                      const fdds::RequestedDeadlineMissedStatus& s) override {
      const bool ours = s.last_instance_handle == owner.followed_ ||
                        s.last_instance_handle == owner.followed_protected_;
      (ours ? misses : foreign_misses).fetch_add(1, std::memory_order_relaxed);
    }
    FilteredReader& owner;
    adcs::msg::Attitude sample;
    std::atomic<int> matched{0};
    std::atomic<std::uint64_t> misses{0};
    std::atomic<std::uint64_t> foreign_misses{0};
  };

  Counts& counts_;
  adcs::dds::SequenceGate gate_;
  adcs::dds::FaultCounters faults_{adcs::idl::kAttitudeTopic};
  fdds::InstanceHandle_t followed_;
  fdds::InstanceHandle_t followed_protected_;
  Listener listener_{*this};
  fdds::Topic* topic_{nullptr};
  fdds::ContentFilteredTopic* filtered_{nullptr};
  fdds::Subscriber* subscriber_{nullptr};
  fdds::DataReader* reader_{nullptr};
};

struct ReaderResult {
  double cpu_ns{0};
  std::uint64_t delivered{0}, admitted{0}, datagrams{0}, misses{0}, foreign_misses{0};
};

int RunReader(adcs::dds::Participant& participant, const std::string& mode, int satellites,
              double seconds, double warmup_s, double match_timeout_s, bool infinite_lease) {
  Counts counts;
  adcs::dds::SequenceGate gate;
  adcs::dds::FaultCounters faults(adcs::idl::kAttitudeTopic);
  std::unique_ptr<adcs::dds::Reader<adcs::msg::AttitudePubSubType>> plain;
  std::unique_ptr<FilteredReader> filtered;
  if (mode == "plain") {
    // The rig's reader, with the profile's lease as it is.
    if (infinite_lease) throw std::runtime_error("--lease infinite needs --mode filter");
    plain = std::make_unique<adcs::dds::Reader<adcs::msg::AttitudePubSubType>>(
        participant, adcs::idl::kAttitudeTopic, adcs::idl::qos::kRtSensorReader, kFollowed,
        [&](const adcs::msg::Attitude& a, const fdds::SampleInfo& info, std::int64_t) {
          counts.delivered.fetch_add(1, std::memory_order_relaxed);
          if (adcs::dds::Admit(a, info, kFollowed, gate, faults)) {
            counts.admitted.fetch_add(1, std::memory_order_relaxed);
          }
        });
  } else {
    filtered = std::make_unique<FilteredReader>(participant, counts, infinite_lease);
  }
  const auto matched = [&] { return plain ? plain->matched() : filtered->matched(); };
  const auto misses = [&] { return plain ? plain->deadline_misses() : filtered->deadline_misses(); };
  const auto foreign = [&] { return plain ? plain->foreign_misses() : filtered->foreign_misses(); };
  const std::int64_t match_end = adcs::rt::NowNs() + static_cast<std::int64_t>(match_timeout_s * 1e9);
  while (matched() < satellites) {
    if (adcs::rt::NowNs() > match_end || adcs::rt::StopRequested().load()) {
      spdlog::error("adcs_key_filter_bench: {} of {} writers matched within {:.0f} s", matched(),
                    satellites, match_timeout_s);
      return 2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(warmup_s));
  const std::int64_t t0 = adcs::rt::NowNs();
  const std::int64_t cpu0 = ProcessCpuNs();
  const std::uint64_t udp0 = UdpInDatagrams();
  const std::uint64_t delivered0 = counts.delivered.load(), admitted0 = counts.admitted.load();
  const std::uint64_t misses0 = misses(), foreign0 = foreign();
  adcs::rt::SleepUntil(t0 + static_cast<std::int64_t>(seconds * 1e9));
  const double wall_s = static_cast<double>(adcs::rt::NowNs() - t0) * 1e-9;
  const double cpu_s = static_cast<double>(ProcessCpuNs() - cpu0) * 1e-9;
  const std::uint64_t udp = UdpInDatagrams() - udp0;
  const double delivered = static_cast<double>(counts.delivered.load() - delivered0);
  const double admitted = static_cast<double>(counts.admitted.load() - admitted0);
  std::cout << nlohmann::json{{"mode", mode},
                              {"satellites", satellites},
                              {"wall_s", wall_s},
                              {"cpu_percent", 100.0 * cpu_s / wall_s},
                              {"delivered_per_s", delivered / wall_s},
                              {"admitted_per_s", admitted / wall_s},
                              {"udp_datagrams_per_s", static_cast<double>(udp) / wall_s},
                              {"deadline_misses", misses() - misses0},
                              {"foreign_misses", foreign() - foreign0},
                              {"wrong_satellite", faults.count(adcs::dds::SampleFault::kWrongSatellite)},
                              {"matched", matched()}}
                   .dump()
            << "\n";
  return 0;
}

// One DataWriter per satellite of `ids`, written together at rate_hz. quiet_id stops being
// written quiet_after_s after the first write (its writer stays matched: its instance goes
// silent, as a dead satellite's would).
int RunWriter(adcs::dds::Participant& participant, const std::vector<std::uint32_t>& ids,
              double rate_hz, bool infinite_lease, std::uint32_t quiet_id, double quiet_after_s) {
  fdds::DomainParticipant* dp = participant.native();
  fdds::TypeSupport type(new adcs::msg::AttitudePubSubType());
  if (type.register_type(dp) != ReturnCode_t::RETCODE_OK) throw std::runtime_error("register_type");
  fdds::Topic* topic = dp->create_topic(adcs::idl::kAttitudeTopic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  // In the participant's partition, as the plain reader's dds::Participant subscriber (the
  // default partition matches no satellite's).
  fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
  publisher_qos.partition().push_back(participant.options().partition.c_str());
  fdds::Publisher* publisher = dp->create_publisher(publisher_qos);
  if (topic == nullptr || publisher == nullptr) throw std::runtime_error("could not create topic/publisher");
  fdds::DataWriterQos qos;
  if (publisher->get_datawriter_qos_from_profile(adcs::idl::qos::kRtSensorWriter, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("data_writer profile rt_sensor_writer not found");
  }
  if (infinite_lease) qos.liveliness().lease_duration = eprosima::fastrtps::c_TimeInfinite;
  std::vector<fdds::DataWriter*> writers;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    fdds::DataWriter* w = publisher->create_datawriter(topic, qos);
    if (w == nullptr) throw std::runtime_error("could not create writer (permissions?)");
    writers.push_back(w);
  }
  adcs::msg::Attitude sample;
  sample.q_IB({0.0, 0.0, 0.0, 1.0});
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate_hz);
  const std::int64_t start = adcs::rt::NowNs();
  const auto quiet_at = start + static_cast<std::int64_t>(quiet_after_s * 1e9);
  std::int64_t next = start;
  std::uint64_t seq = 0;
  while (!adcs::rt::StopRequested().load()) {
    ++seq;
    const std::int64_t now = adcs::rt::NowNs();
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] == quiet_id && now >= quiet_at) continue;
      sample.satellite_id(ids[i]);
      sample.stamp().seq(seq);
      sample.stamp().mono_ns(now);
      sample.sim_time_s(static_cast<double>(seq) / rate_hz);
      writers[i]->write(&sample);
    }
    next += period_ns;
    adcs::rt::SleepUntil(next);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adcs_key_filter_bench: a keyed reader's cost, plain key check or ContentFilteredTopic"};
  std::string role = "reader", mode = "plain", qos_file, transport = adcs::idl::qos::kUdpLoopback;
  std::string security_dir;
  std::uint32_t domain = 0;
  int satellites = 1;
  std::vector<std::uint32_t> ids;
  double rate_hz = 100.0, seconds = 5.0, warmup_s = 1.0, match_timeout_s = 20.0;
  double quiet_after_s = -1.0;
  std::uint32_t quiet_id = 0;
  bool infinite_lease = false;
  app.add_option("--role", role, "reader (measures) or writer (publishes until SIGTERM)")
      ->check(CLI::IsMember({"reader", "writer"}))->capture_default_str();
  app.add_option("--mode", mode, "reader: plain (dds::Reader + key check) or filter (ContentFilteredTopic)")
      ->check(CLI::IsMember({"plain", "filter"}))->capture_default_str();
  app.add_option("--qos", qos_file, "QoS profile file (default: the rig's, as every rig process finds it)");
  app.add_option("--transport", transport, "participant profile")
      ->check(CLI::IsMember({adcs::idl::qos::kUdpLoopback, adcs::idl::qos::kShm}))->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id (key-filter.sh runs each trial in its own network and mount namespace)")
      ->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--security-dir", security_dir,
                 "DDS Security: make-pki.sh's folder (writers as plant_sim, the reader as controller)");
  app.add_option("--satellites", satellites, "reader: writers (satellites) to wait for")->capture_default_str();
  app.add_option("--seconds", seconds, "reader: measured time [s]")->capture_default_str();
  app.add_option("--warmup", warmup_s, "reader: time after matching before measuring [s]")->capture_default_str();
  app.add_option("--match-timeout", match_timeout_s, "reader: how long to wait for the writers [s]")->capture_default_str();
  app.add_option("--ids", ids, "writer: the satellite ids it publishes")->delimiter(',');
  app.add_option("--rate-hz", rate_hz, "writer: samples per second per satellite")->capture_default_str();
  app.add_option("--lease", infinite_lease,
                 "writers and the filtered reader: infinite liveliness lease instead of the profile's")
      ->transform(CLI::CheckedTransformer(std::map<std::string, bool>{{"profile", false}, {"infinite", true}}));
  app.add_option("--quiet-id", quiet_id, "writer: a satellite that stops being written after --quiet-after");
  app.add_option("--quiet-after", quiet_after_s, "writer: [s] after the first write");
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;
  if (role == "writer" && ids.empty()) {
    std::cerr << "adcs_key_filter_bench: --role writer needs --ids\n";
    return 2;
  }
  adcs::rt::InstallStopHandlers();
  try {
    spdlog::set_level(spdlog::level::warn);
    adcs::dds::LoadQosFile(adcs::dds::ResolveQosFile(qos_file));
    // The DDS-SQL filter needs the type's TypeObject, on both sides (the writer evaluates it
    // for writer-side filtering); the rig's generated types have none (no -typeobject).
    registerattitudeTypes();
    adcs::dds::ParticipantOptions options;
    options.domain_id = domain;
    options.profile = transport;
    options.name = "key_filter_" + role;
    options.thread_priority = 0;
    // Both roles stay in one partition (satellite 1's, the default), so every satellite's
    // samples reach the reader: this measures the key check and the filter, as before the
    // rig's one partition per satellite (deploy/RIG.md, "Many satellites").
    if (!security_dir.empty()) {
      options.security = adcs::dds::SecurityFilesIn(security_dir, role == "writer" ? "plant_sim" : "controller");
    }
    adcs::dds::Participant participant(options);
    if (role == "writer") {
      return RunWriter(participant, ids, rate_hz, infinite_lease, quiet_id, quiet_after_s);
    }
    return RunReader(participant, mode, satellites, seconds, warmup_s, match_timeout_s, infinite_lease);
  } catch (const std::exception& e) {
    spdlog::error("adcs_key_filter_bench: {}", e.what());
    return 1;
  }
}
