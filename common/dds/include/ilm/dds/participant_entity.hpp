#pragma once
// The DDS entities a process makes on its participant, made again when the participant rejoins
// the domain (Participant::rejoin(): after this process was stalled for longer than its peers'
// lease of it, docs/robustness.md, "A stalled process rejoins"). A wrapper (Writer, Reader,
// PrimaryWatch, the team's endpoints) holds its DataWriter or DataReader through one of these and
// never keeps the raw pointer: the entity behind it is replaced by a rejoin.
//
// Locking: each entity has a reader-writer lock. Writes, status queries and QoS changes take it
// shared; release() and recreate() take it exclusively. Participant::rejoin() releases the
// readers first (a reader's callback may write: it finishes while the writers still exist) and
// makes them again last.

#include <chrono>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <functional>
#include <shared_mutex>
#include <string>

namespace ilm::dds {

namespace fdds = eprosima::fastdds::dds;

class Participant;

/// What Participant::rejoin() deletes before it deletes the DomainParticipant and makes again
/// after it made a new one.
class ParticipantEntity {
 public:
  enum class Kind { kReader, kWriter };
  virtual ~ParticipantEntity() = default;
  /// Deletes the DDS entity (and whatever was made for it alone, e.g. a partition's publisher).
  virtual void release() = 0;
  /// Makes it again on the participant's current entities, with the QoS it had.
  virtual void recreate() = 0;
};

/// A DataWriter: made by `make` with a QoS, kept with the QoS it has now (set_qos() included).
class WriterEntity final : public ParticipantEntity {
 public:
  /// Makes the writer with `qos` on the participant's current entities; nullptr when it cannot.
  using Make = std::function<fdds::DataWriter*(const fdds::DataWriterQos& qos)>;
  /// Deletes a writer that `make` made.
  using Delete = std::function<void(fdds::DataWriter*)>;

  /// Throws std::runtime_error naming `what` when `make` cannot make the writer.
  WriterEntity(Participant& participant, const std::string& what, const fdds::DataWriterQos& qos, Make make,
               Delete del);
  ~WriterEntity() override;
  WriterEntity(const WriterEntity&) = delete;
  WriterEntity& operator=(const WriterEntity&) = delete;

  /// False when DDS refuses it or there is no writer (a rejoin could not make it again).
  bool write(void* sample);
  int matched() const;
  /// Until every matched reliable reader acknowledged what was written, at most `timeout`.
  bool wait_for_acknowledgments(std::chrono::nanoseconds timeout);
  fdds::DataWriterQos qos() const;
  /// DataWriter::set_qos (e.g. ownership strength); kept for a rejoin when DDS took it.
  bool set_qos(const fdds::DataWriterQos& qos);

  void release() override;
  void recreate() override;

 private:
  Participant& participant_;
  std::string what_;
  Make make_;
  Delete delete_;
  mutable std::shared_mutex mutex_;
  fdds::DataWriterQos qos_;
  fdds::DataWriter* writer_ = nullptr;
};

/// A DataReader with its listener: made by `make`, which holds the QoS and the listener.
class ReaderEntity final : public ParticipantEntity {
 public:
  /// Makes the reader (with its listener) on the participant's current entities; nullptr when it cannot.
  using Make = std::function<fdds::DataReader*()>;
  /// Deletes a reader that `make` made (its listener already unset).
  using Delete = std::function<void(fdds::DataReader*)>;

  /// Throws std::runtime_error naming `what` when `make` cannot make the reader.
  ReaderEntity(Participant& participant, const std::string& what, Make make, Delete del);
  ~ReaderEntity() override;
  ReaderEntity(const ReaderEntity&) = delete;
  ReaderEntity& operator=(const ReaderEntity&) = delete;

  int matched() const;

  void release() override;
  void recreate() override;

 private:
  Participant& participant_;
  std::string what_;
  Make make_;
  Delete delete_;
  mutable std::shared_mutex mutex_;
  fdds::DataReader* reader_ = nullptr;
};

}  // namespace ilm::dds
