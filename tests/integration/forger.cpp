// A participant that forges what only the world may send: a final snapshot
// (the monitor would end the run), a kill order (a launcher would kill robot 0),
// a stop frame for robot 1 (its agent would exit), a second hello for robot 3,
// and a dispose of robot 2's hello (the world would take robot 2 for dead).
// Each writer first waits (bounded) for the reader it targets; it prints how
// many of the four reached one. Without security, the run must refuse them all.
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "dds/dds.hpp"

namespace {

using namespace swarm::wire;

bool wait_matched(dds_entity_t writer) {
  for (int i = 0; i < 200; ++i) {
    if (matched_readers(writer) > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: forger DOMAIN  (CYCLONEDDS_URI names a configuration that peers with the run)\n");
    return 2;
  }
  const int domain = std::stoi(argv[1]);
  Entity pp = make_participant(domain, 1.0);
  Entity t_snap = make_topic(pp.get(), TopicKind::kSnapshot);
  Entity t_order = make_topic(pp.get(), TopicKind::kProcess);
  Entity t_frame = make_topic(pp.get(), TopicKind::kFrame);
  Entity t_hello = make_topic(pp.get(), TopicKind::kHello);
  Entity snap = make_writer(pp.get(), t_snap.get(), TopicKind::kSnapshot, "");
  Entity order = make_writer(pp.get(), t_order.get(), TopicKind::kProcess, "");
  Entity frame = make_writer(pp.get(), t_frame.get(), TopicKind::kFrame, robot_partition(1));
  Entity hello = make_writer(pp.get(), t_hello.get(), TopicKind::kHello, robot_partition(3));
  Entity hello2 = make_writer(pp.get(), t_hello.get(), TopicKind::kHello, robot_partition(2));
  int reached = 0;
  if (wait_matched(snap.get())) {
    swarm_wire_WorldSnapshot m{};
    m.step = 500;
    m.final = true;
    write(snap.get(), m);
    ++reached;
  }
  if (wait_matched(order.get())) {
    swarm_wire_ProcessOrder o{};
    o.robot = 0;
    o.action = 0;  // kill
    o.step = 1;
    write(order.get(), o);
    ++reached;
  }
  if (wait_matched(frame.get())) {
    swarm_wire_SensorFrame f{};
    f.robot = 1;
    f.stop = true;
    write(frame.get(), f);
    ++reached;
  }
  if (wait_matched(hello.get())) {
    swarm_wire_AgentHello h{};
    h.robot = 3;
    h.pid = 1;
    h.host = const_cast<char*>("forger");
    write(hello.get(), h);
    swarm_wire_AgentHello gone{};
    gone.robot = 2;
    gone.host = const_cast<char*>("");
    wait_matched(hello2.get());
    dds_dispose(hello2.get(), &gone);
    ++reached;
  }
  for (dds_entity_t w : {snap.get(), order.get(), frame.get(), hello.get(), hello2.get()}) dds_wait_for_acks(w, DDS_SECS(5));
  std::printf("forger: %d of 4 forgeries reached a reader\n", reached);
  return 0;
}
