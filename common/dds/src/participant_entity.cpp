#include "ilm/dds/participant_entity.hpp"

#include <fastrtps/types/TypesBase.h>
#include <spdlog/spdlog.h>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <mutex>
#include <stdexcept>

#include "ilm/dds/callback_dispatch.hpp"
#include "ilm/dds/participant.hpp"

namespace ilm::dds {

using eprosima::fastrtps::types::ReturnCode_t;

WriterEntity::WriterEntity(Participant& participant, const std::string& what, const fdds::DataWriterQos& qos,
                           Make make, Delete del)
    : participant_(participant), what_(what), make_(std::move(make)), delete_(std::move(del)), qos_(qos) {
  const auto hold = participant_.hold_entities();  // a rejoin under way first makes the new participant
  writer_ = make_(qos_);
  if (!writer_) throw std::runtime_error("cannot create a DataWriter for " + what_);
  participant_.attach(*this, Kind::kWriter);
}

WriterEntity::~WriterEntity() {
  const auto hold = participant_.hold_entities();  // a rejoin under way deletes no writer twice
  participant_.detach(*this);
  if (writer_) delete_(writer_);
}

bool WriterEntity::write(void* sample) {
  const WriteScope writing;  // an intra-process reader's callback runs later, not inside this write
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return writer_ && writer_->write(sample);
}

int WriterEntity::matched() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  if (!writer_) return 0;
  fdds::PublicationMatchedStatus status;
  writer_->get_publication_matched_status(status);
  return status.current_count;
}

bool WriterEntity::wait_for_acknowledgments(std::chrono::nanoseconds timeout) {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  const auto ns = timeout.count();
  return writer_ && writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
                        static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000))) ==
                        ReturnCode_t::RETCODE_OK;
}

fdds::DataWriterQos WriterEntity::qos() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return qos_;
}

bool WriterEntity::set_qos(const fdds::DataWriterQos& qos) {
  // Exclusive: qos_ changes with the writer's QoS, and a rejoin must not make the writer again
  // with the old one meanwhile.
  std::unique_lock<std::shared_mutex> lock(mutex_);
  if (!writer_ || writer_->set_qos(qos) != ReturnCode_t::RETCODE_OK) return false;
  qos_ = qos;
  return true;
}

void WriterEntity::release() {
  std::unique_lock<std::shared_mutex> lock(mutex_);
  if (writer_) delete_(writer_);
  writer_ = nullptr;
}

void WriterEntity::recreate() {
  std::unique_lock<std::shared_mutex> lock(mutex_);
  writer_ = make_(qos_);
  if (!writer_)
    spdlog::error("cannot create the DataWriter for {} again: it writes nothing from now on", what_);
}

ReaderEntity::ReaderEntity(Participant& participant, const std::string& what, Make make, Delete del)
    : participant_(participant), what_(what), make_(std::move(make)), delete_(std::move(del)) {
  const auto hold = participant_.hold_entities();  // a rejoin under way first makes the new participant
  reader_ = make_();
  if (!reader_) throw std::runtime_error("cannot create a DataReader for " + what_);
  participant_.attach(*this, Kind::kReader);
}

ReaderEntity::~ReaderEntity() {
  const auto hold = participant_.hold_entities();  // a rejoin under way deletes no reader twice
  participant_.detach(*this);
  if (!reader_) return;
  reader_->set_listener(nullptr);  // no callback into the owner from now on
  delete_(reader_);
}

int ReaderEntity::matched() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  if (!reader_) return 0;
  fdds::SubscriptionMatchedStatus status;
  reader_->get_subscription_matched_status(status);
  return status.current_count;
}

void ReaderEntity::release() {
  std::unique_lock<std::shared_mutex> lock(mutex_);
  if (!reader_) return;
  reader_->set_listener(nullptr);
  delete_(reader_);
  reader_ = nullptr;
}

void ReaderEntity::recreate() {
  std::unique_lock<std::shared_mutex> lock(mutex_);
  reader_ = make_();
  if (!reader_)
    spdlog::error("cannot create the DataReader for {} again: it takes nothing from now on", what_);
}

}  // namespace ilm::dds
