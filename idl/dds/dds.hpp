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
enum class TopicKind { kCommand, kFrame, kSnapshot, kHello, kMetrics, kRunInfo, kMeasures, kFault, kFaultReply, kProcess, kEvent };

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

/// Partition of robot `id`'s frames.
std::string robot_partition(int id);

/// Number of readers matched by `writer` now.
uint32_t matched_readers(dds_entity_t writer);

/// Takes up to `max` samples with loans; call `f(const T&, const dds_sample_info_t&)` for
/// each, then returns the loan. Returns the number taken.
template <class T, class F>
int take_each(dds_entity_t reader, int max, F&& f) {
  std::vector<void*> buf(static_cast<std::size_t>(max), nullptr);
  std::vector<dds_sample_info_t> info(static_cast<std::size_t>(max));
  const dds_return_t n = dds_take(reader, buf.data(), info.data(), static_cast<size_t>(max),
                                  static_cast<uint32_t>(max));
  if (n < 0) check(n, "dds_take");
  for (dds_return_t i = 0; i < n; ++i) f(*static_cast<const T*>(buf[i]), info[i]);
  if (n > 0) dds_return_loan(reader, buf.data(), n);
  return n;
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
