// DDS-Security files (docs/team-and-security.md): deploy/security/make-certs.sh writes a set that
// check_security_files() passes and Fast DDS accepts, and every fault that Fast DDS reports only
// as "Cannot create participant due to initialization error" is named by file and reason.
// Each ctest case is its own process, so each generates only the sets it uses.

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "ilm/dds/security.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "temp_dir.hpp"

namespace ilm::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using ::testing::AllOf;
using ::testing::HasSubstr;

const std::string kSecurityDir = std::string(ILM_SOURCE_DIR) + "/deploy/security/";
constexpr fdds::DomainId_t kDomain = 200;  // this test's own domain (loopback only)

/// Runs make-certs.sh on the example team into `out`; false (with its output printed) on failure.
bool make_certs(const std::string& out, const std::string& options = "") {
  const std::string log = out + ".log";
  const std::string command = "bash '" + kSecurityDir + "make-certs.sh' '" + kSecurityDir +
                              "team.example.yaml' --out '" + out + "' " + options + " >'" + log + "' 2>&1";
  const int status = std::system(command.c_str());
  if (status != 0) ADD_FAILURE() << command << " failed:\n" << read_file(log);
  return status == 0;
}

/// Sets generated once per process: "fresh", "other" (another CA) and "expired", "future"
/// (permissions windows in the past and in the future).
const std::string& set(const std::string& name) {
  static TempDir root;
  static std::map<std::string, std::string> made;
  static const std::map<std::string, std::string> kOptions = {
      {"fresh", ""},
      {"other", ""},
      {"expired", "--not-before 20200101000000 --not-after 20200102000000"},
      {"future", "--not-before 20991231000000 --not-after 21000101000000"}};
  if (auto it = made.find(name); it != made.end()) return it->second;
  const std::string dir = root.path(name);
  EXPECT_TRUE(make_certs(dir, kOptions.at(name)));
  return made[name] = dir;
}

/// The expected error of one bad set: the message must name `file` and say `reason`.
struct Fault {
  std::string name;
  std::function<SecurityFiles()> files;
  std::function<std::string(const SecurityFiles&)> file;
  std::string reason;
};

SecurityFiles robot1() {
  return security_files_for(set("fresh"), "robot1", false);
}

const Fault kFaults[] = {
    {"missing_governance",
     [] {
       SecurityFiles f = robot1();
       f.governance = set("fresh") + "/no_such_governance.smime";
       return f;
     },
     [](const SecurityFiles& f) { return f.governance; }, "does not exist"},
    {"unsigned_permissions_xml",
     [] {
       SecurityFiles f = robot1();
       f.permissions = set("fresh") + "/permissions_robot1.xml";
       return f;
     },
     [](const SecurityFiles& f) { return f.permissions; }, "unsigned"},
    {"expired_permissions", [] { return security_files_for(set("expired"), "robot1", false); },
     [](const SecurityFiles& f) { return f.permissions; }, "expired"},
    {"permissions_not_yet_valid", [] { return security_files_for(set("future"), "bench", true); },
     [](const SecurityFiles& f) { return f.permissions; }, "not yet valid"},
    {"certificate_from_another_ca",
     [] {
       SecurityFiles f = robot1();
       f.identity_certificate = set("other") + "/robot1_cert.pem";
       f.private_key = set("other") + "/robot1_key.pem";
       return f;
     },
     [](const SecurityFiles& f) { return f.identity_certificate; }, "not signed by the identity CA"},
    {"key_of_another_member",
     [] {
       SecurityFiles f = robot1();
       f.private_key = set("fresh") + "/robot2_key.pem";
       return f;
     },
     [](const SecurityFiles& f) { return f.private_key; }, "does not match the certificate"},
    {"permissions_signed_by_another_ca",
     [] {
       SecurityFiles f = robot1();
       f.permissions = set("other") + "/permissions_robot1.smime";
       return f;
     },
     [](const SecurityFiles& f) { return f.permissions; }, "signature does not verify"},
    {"permissions_of_another_member",
     [] {
       SecurityFiles f = robot1();
       f.permissions = set("fresh") + "/permissions_robot2.smime";
       return f;
     },
     [](const SecurityFiles& f) { return f.permissions; },
     "no grant with subject_name \"CN=robot1,O=bitbots\""},
    {"permissions_given_as_governance",
     [] {
       SecurityFiles f = robot1();
       f.governance = f.permissions;
       return f;
     },
     [](const SecurityFiles& f) { return f.governance; }, "no <domain_access_rules>"},
    {"xml_given_as_certificate",
     [] {
       SecurityFiles f = robot1();
       f.identity_ca = set("fresh") + "/governance_team.xml";
       return f;
     },
     [](const SecurityFiles& f) { return f.identity_ca; }, "not a PEM certificate"},
};

/// ctest names the cases by this, not by a byte dump of the struct.
void PrintTo(const Fault& fault, std::ostream* out) {
  *out << fault.name;
}

class SecurityFault : public ::testing::TestWithParam<Fault> {};

TEST_P(SecurityFault, NamesTheFileAndTheReason) {
  const SecurityFiles files = GetParam().files();
  try {
    check_security_files(files);
    FAIL() << "check_security_files accepted the bad set";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr(GetParam().file(files)), HasSubstr(GetParam().reason)));
  }
}

INSTANTIATE_TEST_SUITE_P(Faults, SecurityFault, ::testing::ValuesIn(kFaults),
                         [](const ::testing::TestParamInfo<Fault>& test) { return test.param.name; });

TEST(SecurityFiles, FreshSetPassesForEveryMemberAndVariant) {
  for (const std::string member : {"robot1", "robot2", "robot3", "bench"}) {
    for (const bool all_topics : {false, true}) {
      EXPECT_NO_THROW(check_security_files(security_files_for(set("fresh"), member, all_topics)))
          << member << (all_topics ? " (all topics)" : " (team topics)");
    }
  }
}

TEST(SecurityFiles, RerunKeepsTheCaAndMemberKeys) {
  const std::string dir = set("fresh");
  const std::string ca = read_file(dir + "/ca_cert.pem"), key = read_file(dir + "/robot1_key.pem");
  const std::string cert = read_file(dir + "/robot1_cert.pem");
  ASSERT_FALSE(ca.empty());
  ASSERT_TRUE(make_certs(dir));
  EXPECT_EQ(read_file(dir + "/ca_cert.pem"), ca);
  EXPECT_EQ(read_file(dir + "/robot1_key.pem"), key);
  EXPECT_EQ(read_file(dir + "/robot1_cert.pem"), cert);
  EXPECT_NO_THROW(check_security_files(robot1()));
  // --force starts over: a new CA, so an old certificate no longer belongs to the team.
  ASSERT_TRUE(make_certs(dir, "--force"));
  EXPECT_NE(read_file(dir + "/ca_cert.pem"), ca);
  EXPECT_NE(read_file(dir + "/robot1_key.pem"), key);
}

TEST(SecurityFiles, ApplySecuritySetsAbsoluteFileUris) {
  fdds::DomainParticipantQos qos;
  apply_security(qos, security_files_for("relative/dir", "robot1", true));
  apply_security(qos, security_files_for("relative/dir", "robot1", false));  // replaces, no duplicates
  const auto* permissions = eprosima::fastrtps::rtps::PropertyPolicyHelper::find_property(
      qos.properties(), "dds.sec.access.builtin.Access-Permissions.permissions");
  ASSERT_NE(permissions, nullptr);
  EXPECT_EQ(*permissions,
            "file://" + (std::filesystem::current_path() / "relative/dir/permissions_robot1.smime").string());
  // Fast DDS's own default properties (fastdds.physical_data.*) stay; ours appear once each.
  const auto& properties = qos.properties().properties();
  const auto is_security = [](const auto& property) { return property.name().rfind("dds.sec.", 0) == 0; };
  EXPECT_EQ(std::count_if(properties.begin(), properties.end(), is_security), 9);
}

// --- Fast DDS itself ------------------------------------------------------------------------------

/// Builtin transports off, one UDPv4 transport on 127.0.0.1 and a loopback initial peer: no packet
/// may leave this machine (docs/deployments.md, loopback only).
fdds::DomainParticipantQos loopback_qos() {
  using eprosima::fastrtps::rtps::IPLocator;
  fdds::DomainParticipantQos qos;
  qos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  qos.transport().user_transports.push_back(udp);
  eprosima::fastrtps::rtps::Locator_t loopback;
  loopback.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(loopback, 127, 0, 0, 1);
  qos.wire_protocol().builtin.initialPeersList.push_back(loopback);
  qos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(loopback);
  qos.wire_protocol().default_unicast_locator_list.push_back(loopback);
  return qos;
}

/// One secured participant, deleted with everything in it before the next one exists.
class SecuredParticipant {
 public:
  explicit SecuredParticipant(const SecurityFiles& files) {
    fdds::DomainParticipantQos qos = loopback_qos();
    apply_security(qos, files);
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(kDomain, qos);
  }
  ~SecuredParticipant() {
    if (!participant_) return;
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  SecuredParticipant(const SecuredParticipant&) = delete;
  SecuredParticipant& operator=(const SecuredParticipant&) = delete;

  fdds::DomainParticipant* get() const { return participant_; }

  /// Whether access control lets this member write (or read) team/pose in `partition`.
  bool can_use_team_pose(bool write, const std::string& partition) {
    if (!topic_) {
      fdds::TypeSupport type(new ilm::msg::FusedStatePubSubType());
      type.register_type(participant_);
      topic_ = participant_->create_topic("team/pose", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    }
    if (!topic_) return false;
    if (write) {
      fdds::PublisherQos qos;
      if (!partition.empty()) qos.partition().push_back(partition.c_str());
      fdds::Publisher* publisher = participant_->create_publisher(qos);
      return publisher && publisher->create_datawriter(topic_, fdds::DATAWRITER_QOS_DEFAULT) != nullptr;
    }
    fdds::SubscriberQos qos;
    if (!partition.empty()) qos.partition().push_back(partition.c_str());
    fdds::Subscriber* subscriber = participant_->create_subscriber(qos);
    return subscriber && subscriber->create_datareader(topic_, fdds::DATAREADER_QOS_DEFAULT) != nullptr;
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Topic* topic_ = nullptr;
};

TEST(SecuredFastDds, AcceptsTheGeneratedSetAndEnforcesTheGrants) {
  for (const bool all_topics : {false, true}) {
    const SecurityFiles robot = security_files_for(set("fresh"), "robot1", all_topics);
    ASSERT_NO_THROW(check_security_files(robot));
    SecuredParticipant participant(robot);
    ASSERT_NE(participant.get(), nullptr) << "Fast DDS refused files that check_security_files passed";
    EXPECT_TRUE(participant.can_use_team_pose(true, "team_bitbots"));
    EXPECT_TRUE(participant.can_use_team_pose(false, "team_bitbots"));
    EXPECT_FALSE(participant.can_use_team_pose(true, "")) << "the grants are limited to the team partition";
  }
  SecuredParticipant laptop(security_files_for(set("fresh"), "bench", false));
  ASSERT_NE(laptop.get(), nullptr);
  EXPECT_TRUE(laptop.can_use_team_pose(false, "team_bitbots"));
  EXPECT_FALSE(laptop.can_use_team_pose(true, "team_bitbots")) << "a laptop must not inject teammate poses";
}

TEST(SecuredFastDds, RefusesExpiredPermissionsWithoutSayingWhy) {
  const SecurityFiles expired = security_files_for(set("expired"), "robot1", false);
  EXPECT_THROW(check_security_files(expired), std::runtime_error);
  SecuredParticipant participant(expired);
  EXPECT_EQ(participant.get(), nullptr) << "Fast DDS accepted expired permissions";
}

}  // namespace
}  // namespace ilm::dds
