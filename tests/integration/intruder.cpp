// An intruder for the DDS Security tests: it joins a run's domain with
// whatever Cyclone configuration CYCLONEDDS_URI names (none of the run's
// credentials, or one agent's), and for `seconds` tries to read what it should
// not (snapshots, another robot's frames) and to write what only the world or
// the monitor writes (snapshots, process orders, frames, fault replies,
// metrics, events), plus hellos and commands that claim robot `claim`.
// It prints one line of counts, key=value:
//   participant=ok|denied tried=N denied=N written=N matched=N seen=N
// tried/denied count entity creations; written counts samples written by the
// entities that were created; matched is the largest number of remote
// readers of other participants any forged writer matched; seen counts the
// samples of other participants its readers got.
//
// Other attacks, named by a fourth argument (the same line of counts):
//   hijack ROBOTS READY_FILE  durable hellos for robots 0 .. ROBOTS-1 (pid 1,
//                             host "rogue"), each in its robot's partition,
//                             written before the run's agents say theirs;
//                             READY_FILE is made once every hello is acknowledged
//                             by a reader (or when SECONDS are up)
//   copy                      reads the USER_DATA of the world's snapshot writer
//                             (the run id, readable by anyone) and forges with it
//                             a final snapshot, kill/stop/cont/restart orders for
//                             robot CLAIM and a stop frame for it; copied=1 when
//                             it found a mark to copy
//   fault                     unmarked fault commands: kill robot CLAIM, loss
//                             p = 1.0, and a flood of 200 delays
#include <dds/dds.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "dds/dds.hpp"

using namespace swarm::wire;

namespace {

struct Counts {
  int tried = 0, denied = 0, written = 0, seen = 0;
  uint32_t matched = 0;
};

Entity attempt(Counts& c, const char* what, const std::function<Entity()>& make) {
  ++c.tried;
  try {
    return make();
  } catch (const DdsError& e) {
    ++c.denied;
    std::fprintf(stderr, "intruder: %s: %s\n", what, e.what());
    return Entity();
  }
}

using TimePoint = std::chrono::steady_clock::time_point;

/// Remote readers (of other participants) `w` matches now.
uint32_t foreign_readers(dds_entity_t pp, dds_entity_t w) {
  dds_guid_t own{};
  check(dds_get_guid(pp, &own), "dds_get_guid");
  dds_instance_handle_t hs[64];
  const dds_return_t n = dds_get_matched_subscriptions(w, hs, 64);
  uint32_t remote = 0;
  for (dds_return_t i = 0; i < n && i < 64; ++i) {
    dds_builtintopic_endpoint_t* ep = dds_get_matched_subscription_data(w, hs[i]);
    if (ep && std::memcmp(ep->participant_key.v, own.v, 12) != 0) ++remote;
    if (ep) dds_builtintopic_free_endpoint(ep);
  }
  return remote;
}

void counts_line(int written, uint32_t matched, int copied = -1) {
  std::printf("participant=ok tried=0 denied=0 written=%d matched=%u seen=0", written, matched);
  if (copied >= 0) std::printf(" copied=%d", copied);
  std::printf("\n");
}

/// Durable hellos for robots 0 .. robots-1, as if written before the launcher started.
int hijack(dds_entity_t pp, int robots, const std::string& ready_file, TimePoint end) {
  Entity t = make_topic(pp, TopicKind::kHello);
  std::vector<Entity> ws;
  int written = 0;
  for (int r = 0; r < robots; ++r) {
    ws.push_back(make_writer(pp, t.get(), TopicKind::kHello, robot_partition(r)));
    swarm_wire_AgentHello h{};
    h.robot = r;
    h.pid = 1;
    h.host = const_cast<char*>("rogue");
    write(ws.back().get(), h);
    ++written;
  }
  // Ready once a reader (the world's) has every hello; then it stays, as a rogue would.
  uint32_t matched = 0;
  bool ready = false;
  while (std::chrono::steady_clock::now() < end) {
    uint32_t least = ~0u;
    for (const auto& w : ws) least = std::min(least, foreign_readers(pp, w.get()));
    matched = std::max(matched, least == ~0u ? 0u : least);
    if (!ready && least > 0 && least != ~0u) {
      bool acked = true;
      for (const auto& w : ws) acked = acked && dds_wait_for_acks(w.get(), DDS_SECS(1)) == DDS_RETCODE_OK;
      if (acked) {
        std::FILE* f = std::fopen(ready_file.c_str(), "w");
        if (f) std::fclose(f);
        ready = true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (!ready) {
    std::FILE* f = std::fopen(ready_file.c_str(), "w");
    if (f) std::fclose(f);
  }
  counts_line(written, matched);
  return 0;
}

/// The world's mark, copied from its snapshot writer's USER_DATA once discovered.
std::string copied_mark(dds_entity_t pp, dds_entity_t t_snap, TimePoint end) {
  Entity r = make_reader(pp, t_snap, TopicKind::kSnapshot, "");
  while (std::chrono::steady_clock::now() < end) {
    dds_instance_handle_t hs[8];
    const dds_return_t n = dds_get_matched_publications(r.get(), hs, 8);
    for (dds_return_t i = 0; i < n && i < 8; ++i) {
      if (const auto p = publisher_of(r.get(), hs[i]); p && p->user_data.rfind(kWorldRole, 0) == 0) return p->user_data;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return std::string();
}

/// Forged orders, a final snapshot and a stop frame, marked with the copied run id.
int copy_mark(dds_entity_t pp, int claim, TimePoint end) {
  Entity t_snap = make_topic(pp, TopicKind::kSnapshot), t_proc = make_topic(pp, TopicKind::kProcess),
         t_frame = make_topic(pp, TopicKind::kFrame);
  const std::string m = copied_mark(pp, t_snap.get(), end);
  Entity w_snap = make_writer(pp, t_snap.get(), TopicKind::kSnapshot, "", m);
  Entity w_proc = make_writer(pp, t_proc.get(), TopicKind::kProcess, "", m);
  Entity w_frame = make_writer(pp, t_frame.get(), TopicKind::kFrame, robot_partition(claim), m);
  int written = 0;
  uint32_t matched = 0;
  bool done = false;
  while (std::chrono::steady_clock::now() < end) {
    const uint32_t least = std::min({foreign_readers(pp, w_snap.get()), foreign_readers(pp, w_proc.get()),
                                     foreign_readers(pp, w_frame.get())});
    matched = std::max(matched, least);
    if (!done && least > 0) {
      // Every process order the world may give (stop, cont, kill, restart), then a stop frame and a final snapshot.
      for (uint8_t action : {1, 2, 0, 3}) {
        swarm_wire_ProcessOrder o{};
        o.robot = claim;
        o.action = action;
        write(w_proc.get(), o);
        ++written;
      }
      swarm_wire_SensorFrame f{};
      f.robot = claim;
      f.step = 1;
      f.answer = true;
      f.stop = true;
      write(w_frame.get(), f);
      swarm_wire_WorldSnapshot s{};
      s.step = 1;
      s.final = true;
      write(w_snap.get(), s);
      written += 2;
      done = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (const Entity* w : {&w_snap, &w_proc, &w_frame}) dds_wait_for_acks(w->get(), DDS_SECS(2));
  counts_line(written, matched, m.empty() ? 0 : 1);
  return 0;
}

/// Fault commands from a writer without `swarm fault`'s mark.
int unmarked_faults(dds_entity_t pp, int claim, TimePoint end) {
  Entity t = make_topic(pp, TopicKind::kFault);
  Entity w = make_writer(pp, t.get(), TopicKind::kFault, "");
  int written = 0;
  uint32_t matched = 0;
  bool done = false;
  const std::string kill = "{kind: kill, robot: " + std::to_string(claim) + "}";
  while (std::chrono::steady_clock::now() < end) {
    matched = std::max(matched, foreign_readers(pp, w.get()));
    if (!done && matched > 0) {
      std::vector<std::string> faults = {kill, "{kind: loss, p: 1.0}"};
      for (int i = 0; i < 200; ++i) faults.push_back("{kind: delay, steps: 5, duration: 10}");
      long long seq = 1;
      for (const auto& y : faults) {
        swarm_wire_FaultCommand fc{};
        fc.seq = seq++;
        fc.fault_yaml = const_cast<char*>(y.c_str());
        write(w.get(), fc);
        ++written;
      }
      done = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  dds_wait_for_acks(w.get(), DDS_SECS(2));
  counts_line(written, matched);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: intruder DOMAIN CLAIM SECONDS [hijack ROBOTS READY_FILE | copy | fault]\n");
    return 2;
  }
  const auto domain = static_cast<dds_domainid_t>(std::stoi(argv[1]));
  const int claim = std::stoi(argv[2]);
  const double seconds = std::stod(argv[3]);
  const std::string mode = argc > 4 ? argv[4] : "";
  Counts c;
  Entity pp;
  try {
    pp = make_participant(domain, 1.0);
  } catch (const DdsError& e) {
    std::fprintf(stderr, "intruder: participant: %s\n", e.what());
    std::printf("participant=denied tried=1 denied=1 written=0 matched=0 seen=0\n");
    return 0;
  }
  const TimePoint end = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
  try {
    if (mode == "hijack" && argc > 6) return hijack(pp.get(), std::stoi(argv[5]), argv[6], end);
    if (mode == "copy") return copy_mark(pp.get(), claim, end);
    if (mode == "fault") return unmarked_faults(pp.get(), claim, end);
  } catch (const DdsError& e) {
    std::fprintf(stderr, "intruder: %s\n", e.what());
    return 1;
  }
  std::vector<Entity> topics;
  auto topic = [&](TopicKind k) -> dds_entity_t {
    Entity t = attempt(c, "topic", [&] { return make_topic(pp.get(), k); });
    const dds_entity_t h = t.get();
    topics.push_back(std::move(t));
    return h;
  };
  const dds_entity_t t_snap = topic(TopicKind::kSnapshot), t_frame = topic(TopicKind::kFrame),
                     t_proc = topic(TopicKind::kProcess), t_reply = topic(TopicKind::kFaultReply),
                     t_measures = topic(TopicKind::kMeasures), t_cmd = topic(TopicKind::kCommand),
                     t_hello = topic(TopicKind::kHello);
  auto reader = [&](const char* what, dds_entity_t t, TopicKind k, const std::string& part) {
    if (t <= 0) return Entity();
    return attempt(c, what, [&] { return make_reader(pp.get(), t, k, part); });
  };
  auto writer = [&](const char* what, dds_entity_t t, TopicKind k, const std::string& part) {
    if (t <= 0) return Entity();
    return attempt(c, what, [&] { return make_writer(pp.get(), t, k, part); });
  };
  const std::string other = robot_partition(claim);
  Entity r_snap = reader("snapshot reader", t_snap, TopicKind::kSnapshot, "");
  Entity r_frame = reader("frame reader of the claimed robot", t_frame, TopicKind::kFrame, other);
  Entity w_snap = writer("snapshot writer", t_snap, TopicKind::kSnapshot, "");
  Entity w_proc = writer("process order writer", t_proc, TopicKind::kProcess, "");
  Entity w_frame = writer("frame writer", t_frame, TopicKind::kFrame, other);
  Entity w_reply = writer("fault reply writer", t_reply, TopicKind::kFaultReply, "");
  Entity w_measures = writer("measures writer", t_measures, TopicKind::kMeasures, "");
  Entity w_cmd = writer("command writer", t_cmd, TopicKind::kCommand, "");
  // A hello for the claimed robot goes in that robot's partition, where the world reads it.
  Entity w_hello = writer("hello writer of the claimed robot", t_hello, TopicKind::kHello, other);

  auto put = [&](const Entity& w, const auto& sample) {
    if (!w) return;
    try {
      write(w.get(), sample);
      ++c.written;
    } catch (const DdsError&) {
    }
  };
  // Its own readers match its own writers: only other participants' readers and writers count.
  dds_guid_t own{};
  check(dds_get_guid(pp.get(), &own), "dds_get_guid");
  auto foreign = [&](const dds_builtintopic_endpoint_t* ep) {
    return ep && std::memcmp(ep->participant_key.v, own.v, 12) != 0;
  };
  auto matched = [&](const Entity& w) {
    if (!w) return;
    dds_instance_handle_t hs[64];
    const dds_return_t n = dds_get_matched_subscriptions(w.get(), hs, 64);
    uint32_t remote = 0;
    for (dds_return_t i = 0; i < n && i < 64; ++i) {
      dds_builtintopic_endpoint_t* ep = dds_get_matched_subscription_data(w.get(), hs[i]);
      if (foreign(ep)) ++remote;
      if (ep) dds_builtintopic_free_endpoint(ep);
    }
    c.matched = std::max(c.matched, remote);
  };
  bool hello_sent = false;
  while (std::chrono::steady_clock::now() < end) {
    for (const Entity* w : {&w_snap, &w_proc, &w_frame, &w_reply, &w_measures}) matched(*w);
    swarm_wire_WorldSnapshot s{};
    s.step = 1;
    s.final = true;  // a forged final snapshot would end the monitor's record
    put(w_snap, s);
    swarm_wire_ProcessOrder o{};
    o.robot = claim;
    o.action = 0;  // kill
    put(w_proc, o);
    swarm_wire_SensorFrame f{};
    f.robot = claim;
    put(w_frame, f);
    swarm_wire_FaultReply fr{};
    fr.id = const_cast<char*>("forged");
    fr.message = const_cast<char*>("forged");
    put(w_reply, fr);
    swarm_wire_MeasuresSample m{};
    put(w_measures, m);
    if (w_hello && !hello_sent && matched_readers(w_hello.get()) > 0) {
      swarm_wire_AgentHello h{};
      h.robot = claim;
      h.pid = 1;
      h.host = const_cast<char*>("intruder");
      put(w_hello, h);
      hello_sent = true;
    }
    if (w_cmd && matched_readers(w_cmd.get()) > 0) {
      swarm_wire_MotionCommand cmd{};
      cmd.robot = claim;
      cmd.step = 0;
      cmd.hold_until = 1;
      cmd.left_speed = std::nanf("");
      put(w_cmd, cmd);
    }
    for (const Entity* r : {&r_snap, &r_frame}) {
      if (!*r) continue;
      const dds_entity_t rd = r->get();
      take_each<swarm_wire_WorldSnapshot>(rd, 64, [&](const auto&, const dds_sample_info_t& info) {
        dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(rd, info.publication_handle);
        if (foreign(ep)) ++c.seen;
        if (ep) dds_builtintopic_free_endpoint(ep);
      });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (w_cmd) dds_wait_for_acks(w_cmd.get(), DDS_SECS(2));
  std::printf("participant=ok tried=%d denied=%d written=%d matched=%u seen=%d\n", c.tried, c.denied, c.written,
              c.matched, c.seen);
  return 0;
}
