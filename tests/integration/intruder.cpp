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
#include <dds/dds.h>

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

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: intruder DOMAIN CLAIM SECONDS\n");
    return 2;
  }
  const auto domain = static_cast<dds_domainid_t>(std::stoi(argv[1]));
  const int claim = std::stoi(argv[2]);
  const double seconds = std::stod(argv[3]);
  Counts c;
  Entity pp;
  try {
    pp = make_participant(domain, 1.0);
  } catch (const DdsError& e) {
    std::fprintf(stderr, "intruder: participant: %s\n", e.what());
    std::printf("participant=denied tried=1 denied=1 written=0 matched=0 seen=0\n");
    return 0;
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
                     t_metrics = topic(TopicKind::kMetrics), t_cmd = topic(TopicKind::kCommand),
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
  Entity w_metrics = writer("metrics writer", t_metrics, TopicKind::kMetrics, "");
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
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  bool hello_sent = false;
  while (std::chrono::steady_clock::now() < end) {
    for (const Entity* w : {&w_snap, &w_proc, &w_frame, &w_reply, &w_metrics}) matched(*w);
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
    swarm_wire_MetricsSample m{};
    put(w_metrics, m);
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
