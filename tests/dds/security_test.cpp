// DDS Security with real participants and Fast DDS's builtin plugins (PKI-DH, Access-Permissions,
// AES-GCM-GMAC), on PKIs that deploy/security/make-pki.sh makes in a temporary folder: who gets
// in, what each role may do, and the refusals of bad security files before a participant exists.
// DDS domains 40..43 and 74 (no other test uses them), on UDPv4 loopback. Fast DDS's intraprocess
// delivery is off in this binary, so samples between participants of this one process go through
// UDP and the crypto plugin as between processes.
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/qos_file.h"
#include "adcs/dds/rig_options.h"
#include "adcs/dds/security_files.h"
#include "adcs/idl/topics.h"
#include "eventually.h"

namespace adcs::dds {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;
using std::chrono::seconds;
using AttitudeReader = Reader<adcs::msg::AttitudePubSubType>;
using AttitudeWriter = Writer<adcs::msg::AttitudePubSubType>;
using test_support::Eventually;

constexpr std::uint32_t kDeliveryDomain = 40;
constexpr std::uint32_t kOtherCaDomain = 41;
constexpr std::uint32_t kPermissionsDomain = 42;
constexpr std::uint32_t kRefusalDomain = 43;
constexpr std::uint32_t kFollowDomain = 74;
// The samples of these tests carry their own satellite id, so that another run on the same domain
// cannot be counted as theirs.
constexpr std::uint32_t kSatellite = 190190;
// Discovery and the PKI-DH handshake take well under a second on loopback; 10 s leaves room for
// a loaded 2-core machine (other suites beside this one) without hiding a real failure.
constexpr seconds kDiscovery{10};

// Runs make-pki.sh into a fresh temporary folder; returns the folder.
std::string MakePki(const std::string& name, const std::string& extra = "") {
  const fs::path dir = fs::temp_directory_path() /
                       ("adcs_security_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  const std::string command = std::string(ADCS_SOURCE_DIR) + "/deploy/security/make-pki.sh " +
                              dir.string() + " " + extra + " 2>/dev/null";
  if (std::system(command.c_str()) != 0) throw std::runtime_error("failed: " + command);
  return dir.string();
}

// The rig's adcs_udp_loopback, but announcing to 32 participant ids instead of the transport's
// default 4: Fast DDS 2.9.1 gives each new participant of a process the next id (ids are not
// reused after a participant is deleted), and these tests make more than 4 in one process when
// the binary runs them all (ctest runs each in its own process).
constexpr const char* kProfile = "security_test_loopback";
constexpr const char* kProfileXml = R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>security_test_lo</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="security_test_loopback">
      <rtps>
        <userTransports><transport_id>security_test_lo</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
)";

ParticipantOptions Secure(std::uint32_t domain, const std::string& pki, const std::string& role) {
  ParticipantOptions o{domain, kProfile, "security_test_" + role};
  o.security = SecurityFilesIn(pki, role);
  return o;
}

ParticipantOptions Plain(std::uint32_t domain, const std::string& name) {
  return ParticipantOptions{domain, kProfile, name};
}

// The attitude samples one reader took, counted by who could have sent them: seq in
// [1, kStrangerSeq) is a secure writer's, seq >= kStrangerSeq a stranger's.
constexpr std::uint64_t kStrangerSeq = 1'000'000;
struct Counts {
  std::atomic<std::uint64_t> secure{0};
  std::atomic<std::uint64_t> stranger{0};
  AttitudeReader::OnSample Counter() {
    return [this](const adcs::msg::Attitude& a, const fdds::SampleInfo&, std::int64_t) {
      if (a.satellite_id() != kSatellite) return;  // another run on the domain
      (a.stamp().seq() < kStrangerSeq ? secure : stranger).fetch_add(1);
    };
  }
};

adcs::msg::Attitude Sample(std::uint64_t seq) {
  adcs::msg::Attitude a;
  a.satellite_id(kSatellite);
  a.stamp().seq(seq);
  a.q_IB({0.0, 0.0, 0.0, 1.0});
  return a;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

class SecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    eprosima::fastrtps::LibrarySettingsAttributes library;
    library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
    LoadQosFile(std::string(ADCS_SOURCE_DIR) + "/deploy/qos/adcs_qos.xml");
    pki_ = MakePki("rig");
    WriteFile(pki_ + "/security_test_qos.xml", kProfileXml);
    LoadQosFile(pki_ + "/security_test_qos.xml");
    other_pki_ = MakePki("other");
    expired_pki_ = MakePki("expired", "--expired-role controller");
  }
  static void TearDownTestSuite() {
    for (const std::string* dir : {&pki_, &other_pki_, &expired_pki_}) fs::remove_all(*dir);
  }

  // The message of the exception creating a participant with `files` throws ("" when none).
  static std::string Refusal(const SecurityFiles& files) {
    ParticipantOptions o{kRefusalDomain, kProfile, "security_test_refused"};
    o.security = files;
    try {
      Participant participant(o);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }

  static inline std::string pki_;
  static inline std::string other_pki_;
  static inline std::string expired_pki_;
};

TEST_F(SecurityTest, TheRigsRolesMatchAndDeliverAndAStrangerGetsNothingIn) {
  // GIVEN plant_sim's identity writing the attitude, the controller's reading it (the rig's
  // PKI), and a stranger without security on the same domain: one participant writing the
  // attitude and reading it, and a second one reading it
  Participant plant(Secure(kDeliveryDomain, pki_, "plant_sim"));
  Participant controller(Secure(kDeliveryDomain, pki_, "controller"));
  Participant stranger(Plain(kDeliveryDomain, "security_test_stranger"));
  Participant stranger_peer(Plain(kDeliveryDomain, "security_test_stranger_peer"));
  Counts at_controller, at_stranger, at_stranger_peer;
  AttitudeWriter plant_writer(plant, idl::kAttitudeTopic, idl::qos::kLockstepWriter);
  AttitudeReader controller_reader(controller, idl::kAttitudeTopic, idl::qos::kLockstepReader,
                                   at_controller.Counter());
  AttitudeWriter stranger_writer(stranger, idl::kAttitudeTopic, idl::qos::kLockstepWriter);
  AttitudeReader stranger_reader(stranger, idl::kAttitudeTopic, idl::qos::kLockstepReader,
                                 at_stranger.Counter());
  AttitudeReader stranger_peer_reader(stranger_peer, idl::kAttitudeTopic,
                                      idl::qos::kLockstepReader, at_stranger_peer.Counter());
  // The secure pair matches, and so do the stranger's two participants: discovery works on
  // this domain for both kinds within the same bound.
  ASSERT_TRUE(Eventually([&] { return plant_writer.matched() >= 1 && controller_reader.matched() >= 1; },
                      kDiscovery));
  ASSERT_TRUE(Eventually([&] { return stranger_writer.matched() >= 2; }, kDiscovery))
      << "the stranger's writer matched " << stranger_writer.matched() << " of its 2 readers";

  // WHEN each writes N samples, one at a time: the stranger's first, then the plant's, each
  // waited for at its own reader (a count, not a sleep)
  constexpr std::uint64_t kSamples = 50;
  for (std::uint64_t i = 1; i <= kSamples; ++i) {
    auto forged = Sample(kStrangerSeq + i);
    ASSERT_TRUE(stranger_writer.Write(forged));
    ASSERT_TRUE(Eventually([&] { return at_stranger_peer.stranger.load() >= i; }, kDiscovery));
    auto sample = Sample(i);
    ASSERT_TRUE(plant_writer.Write(sample));
    ASSERT_TRUE(Eventually([&] { return at_controller.secure.load() >= i; }, kDiscovery));
  }

  // THEN the controller took exactly the plant's N samples and none of the stranger's; the
  // stranger took none of the plant's (only its own) and its peer only the stranger's; the
  // secure participants never matched a stranger's endpoint
  EXPECT_EQ(at_controller.secure.load(), kSamples);
  EXPECT_EQ(at_controller.stranger.load(), 0u);
  EXPECT_EQ(at_stranger.secure.load(), 0u);
  EXPECT_EQ(at_stranger.stranger.load(), kSamples);
  EXPECT_EQ(at_stranger_peer.secure.load(), 0u);
  EXPECT_EQ(at_stranger_peer.stranger.load(), kSamples);
  EXPECT_EQ(plant_writer.matched(), 1);
  EXPECT_EQ(controller_reader.matched(), 1);
  EXPECT_EQ(stranger_writer.matched(), 2);
}

TEST_F(SecurityTest, AnIdentityFromAnotherCaIsNotAdmitted) {
  // GIVEN plant_sim's writer (the rig's PKI), the controller's reader of the same PKI, and a
  // controller's reader whose certificate and signed documents come from another CA
  Participant plant(Secure(kOtherCaDomain, pki_, "plant_sim"));
  Participant controller(Secure(kOtherCaDomain, pki_, "controller"));
  Participant intruder(Secure(kOtherCaDomain, other_pki_, "controller"));
  Counts at_controller, at_intruder;
  AttitudeWriter plant_writer(plant, idl::kAttitudeTopic, idl::qos::kLockstepWriter);
  AttitudeReader controller_reader(controller, idl::kAttitudeTopic, idl::qos::kLockstepReader,
                                   at_controller.Counter());
  AttitudeReader intruder_reader(intruder, idl::kAttitudeTopic, idl::qos::kLockstepReader,
                                 at_intruder.Counter());
  // WHEN the rig's pair has matched (within kDiscovery), and the intruder has had 3 s more: its
  // handshake started when the rig's did, and the rig's took well under a second
  ASSERT_TRUE(Eventually([&] { return plant_writer.matched() >= 1; }, kDiscovery));
  std::this_thread::sleep_for(seconds(3));
  constexpr std::uint64_t kSamples = 20;
  for (std::uint64_t i = 1; i <= kSamples; ++i) {
    auto sample = Sample(i);
    ASSERT_TRUE(plant_writer.Write(sample));
    ASSERT_TRUE(Eventually([&] { return at_controller.secure.load() >= i; }, kDiscovery));
  }
  // THEN the writer matched only the rig's reader, and the intruder took nothing
  EXPECT_EQ(plant_writer.matched(), 1);
  EXPECT_EQ(intruder_reader.matched(), 0);
  EXPECT_EQ(at_intruder.secure.load(), 0u);
  EXPECT_EQ(at_controller.secure.load(), kSamples);
}

TEST_F(SecurityTest, OnTheEncryptedCommandTopicOurSatellitesSilenceIsOurDeadlineMiss) {
  // GIVEN the controller's identity writing satellite kSatellite's torque commands and
  // plant_sim's reading them, following that satellite (the command topic is encrypted: Fast DDS
  // then makes the instance handle the key's MD5, not the key)
  Participant controller(Secure(kFollowDomain, pki_, "controller"));
  Participant plant(Secure(kFollowDomain, pki_, "plant_sim"));
  using Command = adcs::msg::WheelTorqueCommand;
  std::atomic<std::uint64_t> taken{0};
  Writer<adcs::msg::WheelTorqueCommandPubSubType> writer(
      controller, idl::kWheelTorqueCommandTopic, idl::qos::kRtCommandWriter);
  Reader<adcs::msg::WheelTorqueCommandPubSubType> reader(
      plant, idl::kWheelTorqueCommandTopic, idl::qos::kRtCommandReader, kSatellite,
      [&](const Command& c, const fdds::SampleInfo&, std::int64_t) {
        if (c.satellite_id() == kSatellite) taken.fetch_add(1);
      });
  ASSERT_TRUE(Eventually([&] { return writer.matched() >= 1 && reader.matched() >= 1; },
                         kDiscovery));
  // WHEN it writes a few commands, each waited for at the reader, then goes quiet
  constexpr std::uint64_t kCommands = 5;
  for (std::uint64_t i = 1; i <= kCommands; ++i) {
    Command c;
    c.satellite_id(kSatellite);
    c.stamp().seq(i);
    ASSERT_TRUE(writer.Write(c));
    ASSERT_TRUE(Eventually([&] { return taken.load() >= i; }, kDiscovery));
  }
  // THEN the silence is a deadline miss of the followed satellite, and none is another's (the
  // reader once compared the handle with the plain key and counted its own misses as foreign)
  ASSERT_TRUE(Eventually([&] { return reader.deadline_misses() >= 1; }, kDiscovery))
      << "foreign misses: " << reader.foreign_misses();
  EXPECT_EQ(reader.foreign_misses(), 0u);
}

TEST_F(SecurityTest, EachRoleCreatesOnlyTheEndpointsItsPermissionsGrant) {
  // GIVEN the controller's and wheel_bridge's identities
  Participant controller(Secure(kPermissionsDomain, pki_, "controller"));
  Participant bridge(Secure(kPermissionsDomain, pki_, "wheel_bridge"));
  Counts ignored;
  // THEN the controller may write the torque command and read the attitude, not write it
  EXPECT_NO_THROW((void)Writer<adcs::msg::WheelTorqueCommandPubSubType>(
      controller, idl::kWheelTorqueCommandTopic, idl::qos::kRtCommandWriter));
  EXPECT_NO_THROW((void)AttitudeReader(controller, idl::kAttitudeTopic, idl::qos::kRtSensorReader,
                                 ignored.Counter()));
  try {
    AttitudeWriter denied(controller, idl::kAttitudeTopic, idl::qos::kRtSensorWriter);
    FAIL() << "the controller created a writer on adcs/attitude";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("could not create writer on 'adcs/attitude'"),
              std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("controller/permissions.p7s"), std::string::npos)
        << e.what();
  }
  // AND wheel_bridge may read the torque command and write the bus telemetry, not write the
  // command
  EXPECT_NO_THROW((void)Reader<adcs::msg::WheelTorqueCommandPubSubType>(
      bridge, idl::kWheelTorqueCommandTopic, idl::qos::kRtCommandReader,
      [](const auto&, const auto&, std::int64_t) {}));
  EXPECT_NO_THROW((void)Writer<adcs::msg::WheelTelemetryPubSubType>(
      bridge, idl::kMeasuredWheelTelemetryTopic, idl::qos::kRtSensorWriter));
  EXPECT_THROW((void)Writer<adcs::msg::WheelTorqueCommandPubSubType>(
                   bridge, idl::kWheelTorqueCommandTopic, idl::qos::kRtCommandWriter),
               std::runtime_error);
}

TEST_F(SecurityTest, AMissingKeyIsRefusedNamingTheFile) {
  SecurityFiles files = SecurityFilesIn(pki_, "controller");
  files.key = pki_ + "/controller/missing_key.pem";
  const std::string error = Refusal(files);
  EXPECT_EQ(error, "DDS Security: private key " + files.key +
                       ": cannot be read: No such file or directory");
}

TEST_F(SecurityTest, ATamperedPermissionsDocumentIsRefusedNamingTheFile) {
  // GIVEN the controller's permissions with one byte of the signed content changed: the grant
  // of adcs/attitude becomes adcs/attitudE (the signature is left as it was)
  SecurityFiles files = SecurityFilesIn(pki_, "controller");
  std::string text = ReadFile(files.permissions);
  const std::size_t at = text.find("<topic>adcs/attitude</topic>");
  ASSERT_NE(at, std::string::npos);
  text[at + std::string("<topic>adcs/attitud").size()] = 'E';
  files.permissions = pki_ + "/controller/tampered_permissions.p7s";
  WriteFile(files.permissions, text);
  // THEN the participant is refused, naming the file and the failed signature
  const std::string error = Refusal(files);
  EXPECT_EQ(error.rfind("DDS Security: permissions " + files.permissions +
                            ": its signature does not verify against the CA " + files.ca_cert,
                        0),
            0u)
      << error;
}

TEST_F(SecurityTest, AnExpiredCertificateIsRefusedNamingTheFile) {
  const SecurityFiles files = SecurityFilesIn(expired_pki_, "controller");
  const std::string error = Refusal(files);
  EXPECT_EQ(error.rfind("DDS Security: certificate " + files.cert + ": expired: valid until ", 0),
            0u)
      << error;
}

TEST_F(SecurityTest, FilesThatDoNotBelongTogetherAreRefusedNamingTheFile) {
  const SecurityFiles rig = SecurityFilesIn(pki_, "controller");
  const SecurityFiles other = SecurityFilesIn(other_pki_, "controller");
  // A certificate of another CA (with its own key).
  SecurityFiles files = rig;
  files.cert = other.cert;
  files.key = other.key;
  EXPECT_EQ(Refusal(files).rfind("DDS Security: certificate " + other.cert +
                                     ": not issued by the CA " + rig.ca_cert + ": ",
                                 0),
            0u)
      << Refusal(files);
  // Another role's key.
  files = rig;
  files.key = SecurityFilesIn(pki_, "plant_sim").key;
  EXPECT_EQ(Refusal(files), "DDS Security: private key " + files.key +
                                ": not the key of the certificate " + rig.cert);
  // A governance signed by another CA.
  files = rig;
  files.governance = other.governance;
  EXPECT_EQ(Refusal(files).rfind("DDS Security: governance " + other.governance +
                                     ": its signature does not verify against the CA ",
                                 0),
            0u)
      << Refusal(files);
  // Another role's permissions: signed by the rig CA, but granted to plant_sim's subject.
  files = rig;
  files.permissions = SecurityFilesIn(pki_, "plant_sim").permissions;
  EXPECT_EQ(Refusal(files), "DDS Security: permissions " + files.permissions +
                                ": no grant for the subject 'CN=controller,OU=rig,O=adcs-hil' of "
                                "the certificate " + rig.cert +
                                " (granted: 'CN=plant_sim,OU=rig,O=adcs-hil')");
  // An unknown role.
  EXPECT_THROW(SecurityFilesIn(pki_, "stranger"), std::runtime_error);
}

TEST(SecurityOptionsTest, OffByDefaultAndTheRolesFilesWithSecurityDir) {
  // The rig options as plant_sim, controller and wheel_bridge parse them.
  const auto parse = [](std::vector<std::string> args) {
    CLI::App app;
    RigOptions options;
    AddRigOptions(app, options);
    std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
    app.parse(args);
    return options;
  };
  EXPECT_FALSE(EffectiveParticipant(parse({}), "controller").security.enabled());
  const SecurityFiles own =
      EffectiveParticipant(parse({"--security-dir", "/pki"}), "controller").security;
  EXPECT_EQ(own.ca_cert, "/pki/ca/cert.pem");
  EXPECT_EQ(own.cert, "/pki/controller/cert.pem");
  EXPECT_EQ(own.key, "/pki/controller/key.pem");
  EXPECT_EQ(own.governance, "/pki/governance.p7s");
  EXPECT_EQ(own.permissions, "/pki/controller/permissions.p7s");
  EXPECT_EQ(EffectiveParticipant(parse({"--security-dir", "/pki", "--security-role",
                                        "controller_standby"}),
                                 "controller")
                .security.cert,
            "/pki/controller_standby/cert.pem");
  EXPECT_THROW(parse({"--security-dir", "/pki", "--security-role", "stranger"}), CLI::ParseError);
  EXPECT_THROW(parse({"--security-role", "controller"}), CLI::ParseError);
}

}  // namespace
}  // namespace adcs::dds
