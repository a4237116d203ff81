// A misbehaving DDS participant for tests: it joins a run's domain and sends
// commands that claim robots it is not, or robots outside the run, and a
// second hello for a robot that already has a process. The world must drop
// and count every one of them and carry on.
#include <dds/dds.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "dds/dds.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: rogue_agent DOMAIN COUNT\n");
    return 2;
  }
  using namespace swarm::wire;
  const int domain = std::stoi(argv[1]);
  const int count = std::stoi(argv[2]);
  Entity pp = make_participant(domain, 1.0);
  Entity t_cmd = make_topic(pp.get(), TopicKind::kCommand);
  Entity t_hello = make_topic(pp.get(), TopicKind::kHello);
  Entity cmd = make_writer(pp.get(), t_cmd.get(), TopicKind::kCommand, "");
  Entity hello = make_writer(pp.get(), t_hello.get(), TopicKind::kHello, robot_partition(1));
  // Wait until the world reads us.
  for (int i = 0; i < 100 && matched_readers(cmd.get()) == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  swarm_wire_AgentHello h{};
  h.robot = 1;  // robot 1 already has its own process
  h.pid = 1;
  h.host = const_cast<char*>("rogue");
  write(hello.get(), h);
  for (int k = 0; k < count; ++k) {
    swarm_wire_MotionCommand m{};
    m.robot = (k % 2 == 0) ? 0 : 999;  // a foreign id, then an id outside the run
    m.step = 0;
    m.hold_until = 1;
    m.left_speed = std::nanf("");
    write(cmd.get(), m);
  }
  dds_wait_for_acks(cmd.get(), DDS_SECS(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  return 0;
}
