#include "ilm/dds/ownership.hpp"

#include <fastrtps/types/TypesBase.h>
#include <spdlog/spdlog.h>

#include <stdexcept>
#include <utility>

namespace ilm::dds {

SolverOwnership::SolverOwnership(std::string name, int rank) : name_(std::move(name)), rank_(rank) {
  if (rank < 0 || rank >= kEligibleBonus)
    throw std::invalid_argument("ownership strength " + std::to_string(rank) + " not in [0, " +
                                std::to_string(kEligibleBonus) + ")");
}

int SolverOwnership::strength() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return demoted_ ? rank_ : kEligibleBonus + rank_;
}

int SolverOwnership::strength_for(const std::string& primary) const {
  return primary == name_ ? kEligibleBonus + rank_ : rank_;
}

void SolverOwnership::set_demoted(bool demoted) {
  std::lock_guard<std::mutex> lock(mutex_);
  demoted_ = demoted;
}

void SolverOwnership::configure(eprosima::fastdds::dds::DataWriterQos& qos) const {
  qos.ownership_strength().value = static_cast<uint32_t>(strength());
}

OwnershipSwitcher::OwnershipSwitcher(SolverOwnership& ownership, WriterEntity& writer)
    : ownership_(ownership), writer_(writer), thread_([this] { run(); }) {}

OwnershipSwitcher::~OwnershipSwitcher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void OwnershipSwitcher::request(const std::string& primary) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = primary;
  }
  wake_.notify_one();
}

void OwnershipSwitcher::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || pending_; });
    if (stop_) return;
    const std::string primary = *pending_;
    pending_.reset();
    lock.unlock();
    const int strength = ownership_.strength_for(primary);
    eprosima::fastdds::dds::DataWriterQos qos = writer_.qos();
    if (qos.ownership_strength().value != static_cast<uint32_t>(strength)) {
      qos.ownership_strength().value = static_cast<uint32_t>(strength);
      if (writer_.set_qos(qos)) {
        ownership_.set_demoted(primary != ownership_.name());
        spdlog::info("'{}' is primary: pose_estimate ownership strength {}", primary, strength);
      } else {
        spdlog::error("cannot set the pose_estimate ownership strength to {} (set_qos refused)", strength);
      }
    }
    lock.lock();
  }
}

}  // namespace ilm::dds
