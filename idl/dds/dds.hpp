// The DDS edge shared by every process: RAII owners for Cyclone DDS entities,
// the QoS of every topic (one place, so readers and writers agree), and small
// helpers for IDL sequences. IDL-generated types stay in the DDS edge folders.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "swarm.h"

namespace swarm::wire {

/// A failed DDS call: what() names the call and dds_strretcode's text.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Returns rc when it is not an error; throws DdsError naming `what` otherwise.
dds_return_t check(dds_return_t rc, const char* what);

/// Sole owner of one DDS entity: deleting it deletes its children too.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t h, const char* what) : handle_(static_cast<dds_entity_t>(check(h, what))) {}
  ~Entity() { reset(); }
  Entity(Entity&& o) noexcept : handle_(std::exchange(o.handle_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      handle_ = std::exchange(o.handle_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  void reset() {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = 0;
  }

 private:
  dds_entity_t handle_ = 0;
};

/// The topics of a run and their QoS.
enum class TopicKind { kCommand, kFrame, kSnapshot, kHello, kRunInfo, kMeasures, kFault, kFaultReply, kProcess, kEvent };

/// The DDS topic name of `kind` ("swarm_frame", ...).
const char* topic_name(TopicKind kind);

/// Snapshots a late-joining reader (a restarted monitor) still gets: the
/// writer keeps every snapshot a live reader has not acknowledged (KEEP_ALL),
/// and the last kSnapshotReplay ones for readers that join later.
inline constexpr int kSnapshotReplay = 200;

/// A participant on the domain of CYCLONEDDS_URI (or `domain`), with a
/// liveliness lease so that a killed process is noticed within about `lease_s`.
Entity make_participant(dds_domainid_t domain, double lease_s);

/// Creates the topic of `kind` on participant `pp` with its QoS.
Entity make_topic(dds_entity_t pp, TopicKind kind);

/// A reader of `topic` in a subscriber of `partition` (empty: the default partition).
Entity make_reader(dds_entity_t pp, dds_entity_t topic, TopicKind kind, const std::string& partition);

/// A writer of `topic` in a publisher of `partition` (empty: the default partition).
Entity make_writer(dds_entity_t pp, dds_entity_t topic, TopicKind kind, const std::string& partition);

/// A writer whose USER_DATA QoS holds `user_data` (readers see it at discovery).
/// `max_blocking`: how long a write may wait for the history to drain before
/// it fails with DDS_RETCODE_TIMEOUT (negative: the topic's, 10 s).
Entity make_writer(dds_entity_t pp, dds_entity_t topic, TopicKind kind, const std::string& partition,
                   const std::string& user_data, dds_duration_t max_blocking = -1);

/// What a run's processes know of their run: its id (SWARM_RUN_ID) and its
/// secret (SWARM_RUN_SECRET, common/vouch.hpp); either may be empty (a
/// process started by hand, not by the launcher: then nothing is checked).
struct RunKey {
  std::string id;
  std::string secret;
};

/// The run id every process of a run is given (environment SWARM_RUN_ID; empty when unset).
std::string run_id_from_env();
/// The run's id and secret from the environment.
RunKey run_key_from_env();
/// The run's id and secret from a run folder's dds/secret (two lines; empty when absent).
RunKey read_run_key(const std::string& path);

/// Roles of marked writers: the world's (frames, snapshots, process orders,
/// fault replies) and `swarm fault`'s (fault commands).
inline constexpr const char* kWorldRole = "swarm-world";
inline constexpr const char* kFaultRole = "swarm-fault";

/// The USER_DATA of a writer of `role` on participant `pp`: "<role> <run id>",
/// and with a secret " <tag of (role, run id, the participant's GUID prefix)>".
/// Empty without a run id.
std::string mark(const RunKey& key, const char* role, dds_entity_t pp);
/// True when `user_data` is what mark() gives for `role` on the participant
/// whose GUID is `participant` (16 bytes). Always true without a run id.
bool mark_holds(const RunKey& key, const char* role, const std::string& user_data, const unsigned char* participant);

/// The USER_DATA of robot `robot`'s hello writer, process `pid`, on participant
/// `pp`: "swarm-agent <tag of (hello, run id, robot, pid, GUID prefix)>"; empty without a secret.
std::string hello_mark(const RunKey& key, int robot, long pid, dds_entity_t pp);
/// True when `user_data` is hello_mark() for that robot, pid and participant. Always true without a secret.
bool hello_mark_holds(const RunKey& key, int robot, long pid, const std::string& user_data,
                      const unsigned char* participant);

/// What discovery says of a remote writer matched by `reader`.
struct Publisher {
  std::string user_data;
  unsigned char participant[16] = {};
};
/// The publication `publication` matched by `reader`, if it is (still) known.
std::optional<Publisher> publisher_of(dds_entity_t reader, dds_instance_handle_t publication);

/// The 12-byte GUID prefix of a participant's 16-byte key, in hex (events name participants by it).
std::string guid_prefix_hex(const unsigned char* participant);

/// Accepts samples only from writers that carry the mark of `role` for the
/// run `key` (all, without a run id), remembering each writer; counts the samples it refuses.
class SenderCheck {
 public:
  SenderCheck(dds_entity_t reader, RunKey key, const char* role) : reader_(reader), key_(std::move(key)), role_(role) {}
  /// True when the sample's writer carries the expected mark.
  bool accepts(const dds_sample_info_t& info);
  std::uint64_t rejected() const { return rejected_; }

 private:
  dds_entity_t reader_;
  RunKey key_;
  const char* role_;
  std::vector<std::pair<dds_instance_handle_t, bool>> known_;
  std::uint64_t rejected_ = 0;
};

/// Partition of robot `id`'s frames.
std::string robot_partition(int id);

/// Number of readers matched by `writer` now.
uint32_t matched_readers(dds_entity_t writer);

/// Sole owner of the samples one dds_take lent: up to `max` samples of T taken
/// from `reader` at construction, given back to it in the destructor, also
/// when the code that reads them throws. Neither copied nor moved (the loan
/// is tied to its buffer's address). Throws DdsError when the take fails.
template <class T>
class Loan {
 public:
  Loan(dds_entity_t reader, int max)
      : reader_(reader), buf_(static_cast<std::size_t>(max), nullptr), info_(static_cast<std::size_t>(max)) {
    const dds_return_t n =
        dds_take(reader, buf_.data(), info_.data(), static_cast<size_t>(max), static_cast<uint32_t>(max));
    n_ = check(n, "dds_take");
  }
  ~Loan() {
    if (n_ > 0) dds_return_loan(reader_, buf_.data(), n_);
  }
  Loan(const Loan&) = delete;
  Loan& operator=(const Loan&) = delete;

  /// Number of samples taken.
  int size() const { return static_cast<int>(n_); }
  /// Sample k (valid data only when info(k).valid_data).
  const T& sample(int k) const { return *static_cast<const T*>(buf_[static_cast<std::size_t>(k)]); }
  const dds_sample_info_t& info(int k) const { return info_[static_cast<std::size_t>(k)]; }

 private:
  dds_entity_t reader_;
  std::vector<void*> buf_;
  std::vector<dds_sample_info_t> info_;
  dds_return_t n_ = 0;
};

/// Takes up to `max` samples with a Loan and calls `f(const T&, const dds_sample_info_t&)`
/// for each; the loan goes back even when f throws (the samples after it are
/// then lost). Returns the number taken.
template <class T, class F>
int take_each(dds_entity_t reader, int max, F&& f) {
  const Loan<T> loan(reader, max);
  for (int k = 0; k < loan.size(); ++k) f(loan.sample(k), loan.info(k));
  return loan.size();
}

/// Points an IDL sequence at a vector's storage (no copy, not released by DDS).
template <class Seq, class V>
void borrow(Seq& seq, V& v) {
  seq._buffer = v.empty() ? nullptr : v.data();
  seq._length = static_cast<uint32_t>(v.size());
  seq._maximum = static_cast<uint32_t>(v.size());
  seq._release = false;
}

/// Copies an IDL sequence into a vector.
template <class T, class Seq>
std::vector<T> copy_sequence(const Seq& seq) {
  return std::vector<T>(seq._buffer, seq._buffer + seq._length);
}

/// Writes one sample; throws on failure.
template <class T>
void write(dds_entity_t writer, const T& sample) {
  check(dds_write(writer, &sample), "dds_write");
}

}  // namespace swarm::wire
