#include "dds/dds.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>

#include "common/vouch.hpp"

namespace swarm::wire {

const char* topic_name(TopicKind k) {
  switch (k) {
    case TopicKind::kCommand: return "swarm_command";
    case TopicKind::kFrame: return "swarm_frame";
    case TopicKind::kSnapshot: return "swarm_snapshot";
    case TopicKind::kHello: return "swarm_hello";
    case TopicKind::kRunInfo: return "swarm_run";
    case TopicKind::kMeasures: return "swarm_measures";
    case TopicKind::kFault: return "swarm_fault";
    case TopicKind::kFaultReply: return "swarm_fault_reply";
    case TopicKind::kProcess: return "swarm_process";
    case TopicKind::kEvent: return "swarm_event";
  }
  return "?";
}

namespace {

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

Qos new_qos() { return Qos(dds_create_qos()); }

const dds_topic_descriptor_t* descriptor(TopicKind k) {
  switch (k) {
    case TopicKind::kCommand: return &swarm_wire_MotionCommand_desc;
    case TopicKind::kFrame: return &swarm_wire_SensorFrame_desc;
    case TopicKind::kSnapshot: return &swarm_wire_WorldSnapshot_desc;
    case TopicKind::kHello: return &swarm_wire_AgentHello_desc;
    case TopicKind::kRunInfo: return &swarm_wire_RunInfo_desc;
    case TopicKind::kMeasures: return &swarm_wire_MeasuresSample_desc;
    case TopicKind::kFault: return &swarm_wire_FaultCommand_desc;
    case TopicKind::kFaultReply: return &swarm_wire_FaultReply_desc;
    case TopicKind::kProcess: return &swarm_wire_ProcessOrder_desc;
    case TopicKind::kEvent: return &swarm_wire_RunEvent_desc;
  }
  return nullptr;
}

/// The QoS of each topic, for topic, reader and writer alike.
Qos topic_qos(TopicKind k) {
  auto q = new_qos();
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  switch (k) {
    case TopicKind::kCommand:
    case TopicKind::kFrame:
    case TopicKind::kFault:
    case TopicKind::kFaultReply:
      // Every command, frame and fault matters: none may be overwritten.
      // Faults are volatile: a late joiner must not act on old ones.
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
      break;
    case TopicKind::kProcess:
      // Every order matters, and a launcher discovered late still gets them all,
      // in order (each launcher starts before the run's first step, so none of
      // them can be about a process it started later).
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
      dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_durability_service(q.get(), 0, DDS_HISTORY_KEEP_ALL, 0, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED);
      break;
    case TopicKind::kSnapshot:
      // Every snapshot matters (KEEP_ALL: the writer holds each one until every
      // live reader has it). Durable for a bounded replay: a monitor restarted
      // after a crash joins late and gets the snapshots it missed, from the
      // world's history of the last kSnapshotReplay (the durability service's
      // history bounds what is kept for late joiners, not what live readers get).
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
      dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_durability_service(q.get(), 0, DDS_HISTORY_KEEP_LAST, kSnapshotReplay, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
      break;
    case TopicKind::kHello:
      // Late joiners (the world starting after an agent) still see every agent.
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
    case TopicKind::kEvent:
      // The run's events as they are recorded; a watcher that joins late gets the recent ones.
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 64);
      dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
    case TopicKind::kRunInfo:
    case TopicKind::kMeasures:
      // A watcher that joins late gets the run's description and its latest row.
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
  }
  return q;
}

Qos partition_qos(const std::string& partition) {
  auto q = new_qos();
  if (!partition.empty()) dds_qset_partition1(q.get(), partition.c_str());
  return q;
}

}  // namespace

dds_return_t check(dds_return_t rc, const char* what) {
  if (rc < 0) throw DdsError(std::string(what) + ": " + dds_strretcode(rc));
  return rc;
}

Entity make_participant(dds_domainid_t domain, double lease_s) {
  auto q = new_qos();
  dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC,
                      static_cast<dds_duration_t>(std::llround(lease_s * 1e9)));
  return Entity(dds_create_participant(domain, q.get(), nullptr), "dds_create_participant");
}

Entity make_topic(dds_entity_t pp, TopicKind kind) {
  auto q = topic_qos(kind);
  return Entity(dds_create_topic(pp, descriptor(kind), topic_name(kind), q.get(), nullptr),
                "dds_create_topic");
}

Entity make_reader(dds_entity_t pp, dds_entity_t topic, TopicKind kind, const std::string& partition) {
  auto pq = partition_qos(partition);
  const dds_entity_t sub = check(dds_create_subscriber(pp, pq.get(), nullptr), "dds_create_subscriber");
  auto q = topic_qos(kind);
  // The reader belongs to the subscriber, which belongs to the participant: one owner suffices.
  return Entity(dds_create_reader(sub, topic, q.get(), nullptr), "dds_create_reader");
}

Entity make_writer(dds_entity_t pp, dds_entity_t topic, TopicKind kind, const std::string& partition) {
  auto pq = partition_qos(partition);
  const dds_entity_t pub = check(dds_create_publisher(pp, pq.get(), nullptr), "dds_create_publisher");
  auto q = topic_qos(kind);
  return Entity(dds_create_writer(pub, topic, q.get(), nullptr), "dds_create_writer");
}

Entity make_writer(dds_entity_t pp, dds_entity_t topic, TopicKind kind, const std::string& partition,
                   const std::string& user_data, dds_duration_t max_blocking) {
  auto pq = partition_qos(partition);
  const dds_entity_t pub = check(dds_create_publisher(pp, pq.get(), nullptr), "dds_create_publisher");
  auto q = topic_qos(kind);
  // Not part of reader-writer matching: the writer's own choice.
  if (max_blocking >= 0) dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, max_blocking);
  if (!user_data.empty()) dds_qset_userdata(q.get(), user_data.data(), user_data.size());
  return Entity(dds_create_writer(pub, topic, q.get(), nullptr), "dds_create_writer");
}

std::string run_id_from_env() {
  const char* v = std::getenv("SWARM_RUN_ID");
  return v ? std::string(v) : std::string();
}

RunKey run_key_from_env() {
  const char* s = std::getenv("SWARM_RUN_SECRET");
  return RunKey{run_id_from_env(), s ? std::string(s) : std::string()};
}

RunKey read_run_key(const std::string& path) {
  RunKey k;
  std::ifstream in(path);
  std::getline(in, k.id);
  std::getline(in, k.secret);
  return k;
}

namespace {

std::string prefix_of(dds_entity_t pp) {
  dds_guid_t g{};
  check(dds_get_guid(pp, &g), "dds_get_guid");
  return guid_prefix_hex(g.v);
}

}  // namespace

std::string guid_prefix_hex(const unsigned char* participant) { return vouch::hex(participant, 12); }

namespace {

// Appended piece by piece, not with operator+: GCC 12 warns falsely (-Wrestrict) about the latter.
std::string mark_text(const RunKey& key, const char* role, const std::string& prefix) {
  std::string m = role;
  m += ' ';
  m += key.id;
  if (!key.secret.empty()) {
    m += ' ';
    m += vouch::tag(key.secret, {role, key.id, prefix});
  }
  return m;
}

std::string hello_text(const RunKey& key, int robot, long pid, const std::string& prefix) {
  std::string m = "swarm-agent ";
  m += vouch::tag(key.secret, {"hello", key.id, std::to_string(robot), std::to_string(pid), prefix});
  return m;
}

}  // namespace

std::string mark(const RunKey& key, const char* role, dds_entity_t pp) {
  return key.id.empty() ? std::string() : mark_text(key, role, prefix_of(pp));
}

bool mark_holds(const RunKey& key, const char* role, const std::string& user_data, const unsigned char* participant) {
  return key.id.empty() || vouch::same(user_data, mark_text(key, role, guid_prefix_hex(participant)));
}

std::string hello_mark(const RunKey& key, int robot, long pid, dds_entity_t pp) {
  return key.secret.empty() ? std::string() : hello_text(key, robot, pid, prefix_of(pp));
}

bool hello_mark_holds(const RunKey& key, int robot, long pid, const std::string& user_data,
                      const unsigned char* participant) {
  return key.secret.empty() || vouch::same(user_data, hello_text(key, robot, pid, guid_prefix_hex(participant)));
}

std::optional<Publisher> publisher_of(dds_entity_t reader, dds_instance_handle_t publication) {
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  if (!ep) return std::nullopt;
  Publisher p;
  std::memcpy(p.participant, ep->participant_key.v, sizeof p.participant);
  void* data = nullptr;
  size_t size = 0;
  if (ep->qos && dds_qget_userdata(ep->qos, &data, &size) && data) {
    p.user_data.assign(static_cast<const char*>(data), size);
    dds_free(data);
  }
  dds_builtintopic_free_endpoint(ep);
  return p;
}

bool SenderCheck::accepts(const dds_sample_info_t& info) {
  if (key_.id.empty()) return true;
  for (const auto& [h, ok] : known_) {
    if (h == info.publication_handle) {
      if (!ok) ++rejected_;
      return ok;
    }
  }
  bool ok = false;
  if (const auto p = publisher_of(reader_, info.publication_handle)) {
    ok = mark_holds(key_, role_, p->user_data, p->participant);
    // A writer not (yet) known is judged again next time; a known one is remembered.
    known_.emplace_back(info.publication_handle, ok);
  }
  if (!ok) ++rejected_;
  return ok;
}

std::string robot_partition(int id) {
  // Appended, not "r" + to_string(id): GCC 12 warns falsely (-Wrestrict) about the latter.
  std::string p = "r";
  p += std::to_string(id);
  return p;
}

uint32_t matched_readers(dds_entity_t writer) {
  dds_publication_matched_status_t st;
  check(dds_get_publication_matched_status(writer, &st), "dds_get_publication_matched_status");
  return st.current_count;
}

}  // namespace swarm::wire
