#include "robot_agent/dds/agent_node.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <cmath>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "dds/dds.hpp"
#include "robot_agent/core/answer.hpp"
#include "robot_agent/core/controller.hpp"
#include "dds/host_id.hpp"

namespace swarm::agent {
namespace {

using Clock = std::chrono::steady_clock;
using wire::Entity;
using wire::TopicKind;

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

/// Realtime radio latency (broadcast to reception here), microseconds; printed at exit.
std::vector<float>& latencies_us() {
  static std::vector<float> v;
  return v;
}

Observation observation_from(const swarm_wire_SensorFrame& f) {
  Observation o;
  o.step = f.step;
  o.ir_left = f.ir_left;
  o.ir_right = f.ir_right;
  o.ir_back = f.ir_back;
  o.lit = f.lit;
  for (uint32_t k = 0; k < f.deliveries._length; ++k) {
    const auto& p = f.deliveries._buffer[k].payload;
    if (p.sent_ns > 0 && latencies_us().size() < 100000) {
      latencies_us().push_back(static_cast<float>(static_cast<double>(monotonic_ns() - p.sent_ns) / 1e3));
    }
    Message m;
    m.sender = p.sender;
    m.round = p.round;
    m.flags = p.flags;
    m.neighbours = wire::copy_sequence<int>(p.neighbours);
    m.tfs = wire::copy_sequence<float>(p.tfs);
    o.heard.push_back(std::move(m));
  }
  return o;
}

void write_command(dds_entity_t writer, int id, std::int64_t step, const Decision& d, const Status& st) {
  const Answer a = answer_for(id, step, d, st);
  swarm_wire_MotionCommand m{};
  m.robot = a.robot;
  m.step = a.step;
  m.hold_until = a.hold_until;
  m.left_speed = a.left;
  m.right_speed = a.right;
  m.motion = a.motion;
  m.wake_mask = a.wake_mask;
  m.state = a.state;
  m.red = a.red;
  m.group = a.group;
  m.degree = a.degree;
  m.insider = a.insider;
  m.outsider = a.outsider;
  m.beta = a.beta;
  std::vector<int32_t> ids;
  std::vector<float> tfs;
  if (a.broadcast) {
    m.has_broadcast = true;
    m.broadcast.sender = a.broadcast->sender;
    m.broadcast.round = a.broadcast->round;
    m.broadcast.flags = a.broadcast->flags;
    m.broadcast.sent_ns = monotonic_ns();
    ids.assign(a.broadcast->neighbours.begin(), a.broadcast->neighbours.end());
    tfs = a.broadcast->tfs;
  }
  wire::borrow(m.broadcast.neighbours, ids);
  wire::borrow(m.broadcast.tfs, tfs);
  wire::write(writer, m);
}

}  // namespace

int run_agent(const scenario::Scenario& s, const AgentOptions& opt, Brain& controller, const std::atomic<bool>& stop) {
  Entity pp = wire::make_participant(opt.domain, opt.lease_s);
  Entity t_cmd = wire::make_topic(pp.get(), TopicKind::kCommand);
  Entity t_frame = wire::make_topic(pp.get(), TopicKind::kFrame);
  Entity t_hello = wire::make_topic(pp.get(), TopicKind::kHello);
  Entity frames = wire::make_reader(pp.get(), t_frame.get(), TopicKind::kFrame, wire::robot_partition(opt.id));
  Entity commands = wire::make_writer(pp.get(), t_cmd.get(), TopicKind::kCommand, "");
  // In its own partition: the world takes a hello for robot i only from partition r<i>.
  Entity hello = wire::make_writer(pp.get(), t_hello.get(), TopicKind::kHello, wire::robot_partition(opt.id));

  std::string host = host_id();  // hostname + network namespace
  swarm_wire_AgentHello h{};
  h.robot = opt.id;
  h.pid = static_cast<int32_t>(getpid());
  h.host = host.data();
  wire::write(hello.get(), h);

  // Frames count only from the run's world.
  wire::SenderCheck from_world(frames.get(), wire::world_mark(wire::run_id_from_env()));
  const bool lockstep = s.mode == scenario::Mode::kLockstep;
  Entity waitset(dds_create_waitset(pp.get()), "dds_create_waitset");
  // Lockstep: frames are served in Cyclone's receive thread (a listener), so a
  // wake costs no hand-over to this thread; this thread only waits for the end.
  // Realtime: this thread serves them, between the decisions its clock makes.
  const dds_entity_t wake = wire::check(
      lockstep ? dds_create_guardcondition(pp.get()) : dds_create_readcondition(frames.get(), DDS_ANY_STATE), "condition");
  wire::check(dds_waitset_attach(waitset.get(), wake, 0), "dds_waitset_attach");
  const double period_s = s.step_ms / 1000.0 / s.time_scale;
  // Written by the frame listener in lockstep, read here.
  std::atomic<bool> world_seen{false};
  std::atomic<bool> done{false};

  // Realtime: the agent's own clock, anchored at each frame; it decides at its
  // own hold_until or when a watched sensor changes.
  Observation latest;
  std::vector<Message> heard;
  std::int64_t anchor_step = 0;
  Clock::time_point anchor_time = Clock::now();
  std::int64_t last_step = -1;
  Decision decision;
  decision.hold_until = 0;
  bool have_anchor = false;
  bool unmatched = false;
  Clock::time_point unmatched_since{};
  auto local_step = [&](Clock::time_point t) {
    return anchor_step + static_cast<std::int64_t>(std::floor(std::chrono::duration<double>(t - anchor_time).count() / period_s));
  };
  auto decide = [&](std::int64_t step) {
    Observation o = latest;
    o.step = std::max(step, last_step + 1);
    o.heard.swap(heard);
    heard.clear();
    decision = controller.step(o);
    last_step = o.step;
    write_command(commands.get(), opt.id, o.step, decision, controller.status());
  };

  auto take_frames = [&] {
    wire::take_each<swarm_wire_SensorFrame>(frames.get(), 16, [&](const swarm_wire_SensorFrame& f, const dds_sample_info_t& info) {
      if (!info.valid_data || done) return;
      if (!from_world.accepts(info)) return;
      world_seen = true;
      if (f.robot != opt.id) return;  // not ours: partitions should make this impossible
      if (f.stop) {
        done = true;
        return;
      }
      Observation o = observation_from(f);
      if (lockstep) {
        if (!f.answer) return;
        if (f.step < last_step) {
          // A frame of a step already answered, delivered again (seen under a
          // loaded scheduler: a robot's answers for some 30 old steps reached
          // the world late, as "unexpected command", and the run's records
          // differed). Stepping the controller on it would change what it
          // decides next: ignore it; the world drops the stale answer anyway.
          spdlog::warn("robot_agent {}: ignored a frame for step {} after step {} (delivered again)", opt.id, f.step,
                       last_step);
          return;
        }
        if (f.step == last_step) {
          // The world asks again (its copy of our answer was lost): answer the same, do not step twice.
          write_command(commands.get(), opt.id, last_step, decision, controller.status());
          return;
        }
        decision = controller.step(o);
        last_step = o.step;
        write_command(commands.get(), opt.id, o.step, decision, controller.status());
        return;
      }
      const bool changed = !have_anchor ||
                           ((decision.wake_mask & kWakeIrLeft) && o.ir_left != latest.ir_left) ||
                           ((decision.wake_mask & kWakeIrRight) && o.ir_right != latest.ir_right) ||
                           ((decision.wake_mask & kWakeIrBack) && o.ir_back != latest.ir_back) ||
                           ((decision.wake_mask & kWakeLight) && o.lit != latest.lit);
      anchor_step = f.step;
      anchor_time = Clock::now();
      have_anchor = true;
      for (auto& m : o.heard) heard.push_back(std::move(m));
      o.heard.clear();
      latest = std::move(o);
      if (changed) decide(f.step);
    });
  };
  std::mutex serving;
  std::string listener_error;
  const std::function<void()> serve_frames = [&] {
    std::lock_guard<std::mutex> lock(serving);
    if (!listener_error.empty()) return;
    try {
      take_frames();
    } catch (const std::exception& e) {
      listener_error = e.what();  // exceptions never cross the callback
    }
    if (done || !listener_error.empty()) dds_set_guardcondition(wake, true);
  };
  struct Listener {
    static void on_data(dds_entity_t, void* arg) { (*static_cast<const std::function<void()>*>(arg))(); }
  };
  // Removed (waiting for a callback under way) before serve_frames goes out of scope.
  struct ListenerGuard {
    dds_entity_t reader = 0;
    ~ListenerGuard() {
      if (reader > 0) dds_set_listener(reader, nullptr);
    }
  } listener_guard;
  if (lockstep) {
    std::unique_ptr<dds_listener_t, decltype(&dds_delete_listener)> l(
        dds_create_listener(const_cast<std::function<void()>*>(&serve_frames)), &dds_delete_listener);
    dds_lset_data_available(l.get(), &Listener::on_data);
    wire::check(dds_set_listener(frames.get(), l.get()), "dds_set_listener");
    listener_guard.reader = frames.get();
    serve_frames();  // what arrived before the listener was set
  }

  while (!stop && !done) {
    dds_duration_t timeout = DDS_SECS(1);
    if (!lockstep && have_anchor) {
      const auto due = anchor_time + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(static_cast<double>(decision.hold_until - anchor_step) * period_s));
      const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(due - Clock::now()).count();
      timeout = std::max<dds_duration_t>(0, std::min<dds_duration_t>(left, DDS_SECS(1)));
    }
    dds_attach_t xs[1];
    wire::check(dds_waitset_wait(waitset.get(), xs, 1, timeout), "dds_waitset_wait");
    std::unique_lock<std::mutex> lock(serving);
    if (!listener_error.empty()) throw std::runtime_error(listener_error);
    if (!lockstep) take_frames();
    lock.unlock();
    if (!lockstep && have_anchor && !done) {
      const auto now_step = local_step(Clock::now());
      if (now_step >= decision.hold_until) decide(now_step);
    }
    if (world_seen && !done) {
      dds_subscription_matched_status_t st;
      wire::check(dds_get_subscription_matched_status(frames.get(), &st), "matched status");
      // Gone for good only after a grace period: a lease can lapse on a starved host.
      if (st.current_count > 0) {
        unmatched = false;
      } else if (!unmatched) {
        unmatched = true;
        unmatched_since = Clock::now();
      }
      if (unmatched && Clock::now() - unmatched_since > std::chrono::seconds(10)) {
        spdlog::warn("robot_agent {}: the world is gone; stopping", opt.id);
        return 1;
      }
    }
  }
  if (from_world.rejected() > 0) {
    // Read by the launcher into summary.json's rejected_messages.
    std::fprintf(stderr, "robot_agent %d: rejected_messages swarm_frame %llu\n", opt.id,
                 static_cast<unsigned long long>(from_world.rejected()));
  }
  if (!lockstep && !latencies_us().empty()) {
    // One line for the latency benchmark (tests/bench/bench.sh latency).
    std::string line = "radio_latency_us ";
    char buf[32];
    for (float v : latencies_us()) {
      std::snprintf(buf, sizeof buf, "%.0f,", static_cast<double>(v));
      line += buf;
    }
    std::fprintf(stderr, "robot_agent %d: %s\n", opt.id, line.c_str());
  }
  return 0;
}

}  // namespace swarm::agent
