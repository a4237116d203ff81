#include "world_server/dds/convert.hpp"

#include <string>

namespace swarm::world {
namespace {

Payload payload_from_wire(const swarm_wire_RadioPayload& p) {
  Payload out;
  out.sender = p.sender;
  out.round = p.round;
  out.flags = p.flags;
  out.sent_ns = p.sent_ns;
  out.neighbours = wire::copy_sequence<int>(p.neighbours);
  out.tfs = wire::copy_sequence<float>(p.tfs);
  return out;
}

}  // namespace

Command command_from_wire(const swarm_wire_MotionCommand& m) {
  Command c;
  c.robot = m.robot;
  c.step = m.step;
  c.left = m.left_speed;
  c.right = m.right_speed;
  c.motion = static_cast<Motion>(m.motion);
  c.hold_until = m.hold_until;
  c.wake_mask = m.wake_mask;
  c.status.state = m.state;
  c.status.red = m.red;
  c.status.group = m.group;
  c.status.degree = m.degree;
  c.status.insider = m.insider;
  c.status.outsider = m.outsider;
  c.status.beta = m.beta;
  if (m.has_broadcast) c.broadcast = payload_from_wire(m.broadcast);
  return c;
}

dds_return_t write_frame(dds_entity_t writer, const Frame& f, bool answer, bool stop) {
  std::vector<swarm_wire_Delivery> ds(f.deliveries.size());
  std::vector<std::vector<int32_t>> ids(f.deliveries.size());
  std::vector<std::vector<float>> tfs(f.deliveries.size());
  for (std::size_t k = 0; k < f.deliveries.size(); ++k) {
    const auto& d = f.deliveries[k];
    ds[k].step = d.step;
    ds[k].payload.sender = d.payload.sender;
    ds[k].payload.round = d.payload.round;
    ds[k].payload.flags = d.payload.flags;
    ds[k].payload.sent_ns = d.payload.sent_ns;
    ids[k].assign(d.payload.neighbours.begin(), d.payload.neighbours.end());
    wire::borrow(ds[k].payload.neighbours, ids[k]);
    tfs[k] = d.payload.tfs;
    wire::borrow(ds[k].payload.tfs, tfs[k]);
  }
  swarm_wire_SensorFrame m{};
  m.robot = f.robot;
  m.step = f.step;
  m.ir_left = f.ir.front_left;
  m.ir_right = f.ir.front_right;
  m.ir_back = f.ir.back;
  m.lit = f.lit;
  m.odometry_left = f.odometry_left;
  m.odometry_right = f.odometry_right;
  m.answer = answer;
  m.stop = stop;
  wire::borrow(m.deliveries, ds);
  const dds_return_t rc = dds_write(writer, &m);
  if (rc == DDS_RETCODE_TIMEOUT) return rc;
  return wire::check(rc, "dds_write");
}

void robot_truth_to_wire(const RobotTruth& t, swarm_wire_RobotTruth& r) {
    r.robot = t.robot;
    r.x = t.pose.position.x();
    r.y = t.pose.position.y();
    r.theta = t.pose.theta;
    r.alive = t.alive;
    r.motion = static_cast<uint8_t>(t.motion);
    r.state = t.status.state;
    r.red = t.status.red;
    r.group = t.status.group;
    r.degree = static_cast<int16_t>(t.status.degree);
    r.insider = t.status.insider;
    r.outsider = t.status.outsider;
    r.beta = static_cast<float>(t.status.beta);
    // Borrowed: t must outlive the write (the callers hold the truth vector).
    auto& heard = const_cast<std::vector<int>&>(t.heard);
    wire::borrow(r.heard, heard);
}

dds_return_t write_snapshot(dds_entity_t writer, const World& world, const std::vector<Event>& events, bool final,
                    double startup_s, double wall_s, std::uint64_t dropped) {
  const auto truth = world.truth();
  std::vector<swarm_wire_RobotTruth> rs(truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const auto& t = truth[i];
    auto& r = rs[i];
    robot_truth_to_wire(t, r);
    r.steps_forward = t.steps[0];
    r.steps_turn = t.steps[1];
    r.steps_reverse = t.steps[2];
    r.steps_stop = t.steps[3];
  }
  std::vector<swarm_wire_RunEvent> es(events.size());
  for (std::size_t k = 0; k < events.size(); ++k) {
    es[k].step = events[k].step;
    es[k].kind = const_cast<char*>(events[k].kind.c_str());
    es[k].robot = events[k].robot;
    es[k].detail = const_cast<char*>(events[k].detail.c_str());
  }
  swarm_wire_WorldSnapshot m{};
  m.step = world.step();
  m.final = final;
  m.startup_s = startup_s;
  m.wall_s = wall_s;
  m.dropped_messages = dropped;
  m.wakes = world.wakes();
  wire::borrow(m.robots, rs);
  wire::borrow(m.events, es);
  const dds_return_t rc = dds_write(writer, &m);
  if (rc == DDS_RETCODE_TIMEOUT) return rc;
  return wire::check(rc, "dds_write");
}

}  // namespace swarm::world
