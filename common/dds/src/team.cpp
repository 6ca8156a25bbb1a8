#include "ilm/dds/team.hpp"

#include <fastrtps/types/TypesBase.h>

#include <algorithm>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <stdexcept>

#include "ilm/dds/callback_dispatch.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm::dds {
namespace {

using eprosima::fastrtps::types::ReturnCode_t;

void check_names(const std::string& team, const std::string& robot_id, bool robot_required) {
  if (!valid_team_name(team))
    throw std::invalid_argument("team name '" + team + "': expected 1 to 32 characters of A-Z a-z 0-9 _ -");
  if (robot_id.size() > 32 || (robot_required && robot_id.empty()))
    throw std::invalid_argument("robot id '" + robot_id + "': expected 1 to 32 characters");
}

}  // namespace

std::string team_partition(const std::string& team) {
  check_names(team, "", false);
  return "team_" + team;
}

msg::TeamPose to_msg(const TeammateSample& s) {
  msg::TeamPose out;
  out.robot_id(s.robot_id);
  out.team(s.team);
  out.stamp(to_stamp(s.stamp));
  out.pose(to_msg(s.pose));
  out.covariance(covariance_to_msg(s.covariance));
  out.quality(s.quality);
  out.localized(s.localized);
  out.active_solver(s.active_solver);
  out.teammates(static_cast<uint16_t>(std::clamp(s.teammates, 0, 65535)));
  out.oldest_teammate_age(s.oldest_teammate_age);
  return out;
}

TeammateSample from_msg(const msg::TeamPose& s) {
  TeammateSample out;
  out.robot_id = s.robot_id().to_string();
  out.team = s.team().to_string();
  out.stamp = to_seconds(s.stamp());
  out.pose = from_msg(s.pose());
  out.covariance = covariance_from_msg(s.covariance());
  out.quality = s.quality();
  out.localized = s.localized();
  out.active_solver = s.active_solver().to_string();
  out.teammates = s.teammates();
  out.oldest_teammate_age = s.oldest_teammate_age();
  return out;
}

TeamPosePublisher::TeamPosePublisher(Participant& participant, const std::string& team,
                                     const std::string& robot_id)
    : team_(team), robot_id_(robot_id) {
  check_names(team, robot_id, true);
  writer_.emplace(
      participant, "'team/pose' in partition " + team_partition(team),
      writer_qos_from_profile(participant, kTeamPoseTopic),
      [&participant, partition = team_partition(team)](const fdds::DataWriterQos& qos) -> fdds::DataWriter* {
        fdds::DomainParticipant* domain = participant.get();
        if (!domain) return nullptr;
        fdds::PublisherQos publisher_qos = domain->get_default_publisher_qos();
        publisher_qos.partition().push_back(partition.c_str());
        fdds::Publisher* publisher = domain->create_publisher(publisher_qos);
        if (!publisher) return nullptr;
        fdds::DataWriter* writer =
            publisher->create_datawriter(participant.topic<msg::TeamPosePubSubType>(kTeamPoseTopic), qos);
        if (!writer) domain->delete_publisher(publisher);
        return writer;
      },
      [&participant](fdds::DataWriter* writer) {
        auto* publisher = const_cast<fdds::Publisher*>(writer->get_publisher());
        publisher->delete_datawriter(writer);
        participant.get()->delete_publisher(publisher);
      });
}

TeamPosePublisher::~TeamPosePublisher() = default;

bool TeamPosePublisher::publish(double stamp, const Pose2& pose, const Eigen::Matrix3d& covariance,
                                bool localized, const std::string& active_solver, const TeamView& view) {
  TeammateSample s;
  s.robot_id = robot_id_;
  s.team = team_;
  s.stamp = stamp;
  s.pose = pose;
  s.covariance = covariance;
  s.quality = team_pose_quality(covariance, localized);
  s.localized = localized;
  s.active_solver = active_solver.substr(0, 32);
  s.teammates = view.teammates;
  s.oldest_teammate_age = view.oldest_age;
  return write(to_msg(s));
}

bool TeamPosePublisher::write(const msg::TeamPose& sample) {
  const WriteScope writing;  // an intra-process reader's callback runs later (callback_dispatch.hpp)
  return writer_->write(const_cast<msg::TeamPose*>(&sample));
}

int TeamPosePublisher::matched() const {
  return writer_->matched();
}

TeammatePoses::TeammatePoses(Participant& participant, const std::string& team,
                             const std::string& own_robot_id, TeammateTableConfig config)
    : team_(team), table_(team, own_robot_id, config) {
  check_names(team, own_robot_id, false);
  reader_.emplace(
      participant, "'team/pose' in partition " + team_partition(team),
      [this, &participant, partition = team_partition(team),
       qos = reader_qos_from_profile(participant, kTeamPoseTopic)]() -> fdds::DataReader* {
        if (!participant.get()) return nullptr;
        return create_reader_in(participant, participant.topic<msg::TeamPosePubSubType>(kTeamPoseTopic), qos,
                                &listener_, partition);
      },
      [&participant, partition = team_partition(team)](fdds::DataReader* reader) {
        delete_reader_in(participant, reader, partition);
      });
}

TeammatePoses::~TeammatePoses() {
  reader_.reset();
}

void TeammatePoses::Listener::on_data_available(fdds::DataReader* reader) {
  msg::TeamPose sample;
  fdds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;  // an instance disposed or without writers: the age drops it
    const TeammateSample s = from_msg(sample);
    const double now = now_seconds();
    std::lock_guard<std::mutex> lock(owner_.mutex_);
    ++owner_.received_;
    owner_.table_.offer(s, now);
  }
}

std::vector<Teammate> TeammatePoses::latest(double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  return table_.latest(now);
}

std::vector<Teammate> TeammatePoses::latest() {
  return latest(now_seconds());
}

TeammatePoses::Counts TeammatePoses::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Counts c;
  c.received = received_;
  c.taken = table_.count(TeammateOffer::Taken);
  c.own = table_.count(TeammateOffer::Own);
  c.malformed = table_.count(TeammateOffer::Malformed);
  c.other_team = table_.count(TeammateOffer::OtherTeam);
  c.stale = table_.count(TeammateOffer::Stale);
  c.older = table_.count(TeammateOffer::Older);
  return c;
}

int TeammatePoses::matched() const {
  return reader_->matched();
}

}  // namespace ilm::dds
