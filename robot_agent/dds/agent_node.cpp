#include "robot_agent/dds/agent_node.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <cmath>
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
    m.sent_step = f.deliveries._buffer[k].step;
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

/// One agent's run: its DDS entities, its controller's clock and the frames it serves (lockstep: in
/// Cyclone's receive thread, a listener; realtime: in the run's thread, between the decisions its
/// clock makes).
class AgentRun {
 public:
  AgentRun(const scenario::Scenario& s, const AgentOptions& opt, Brain& controller)
      : opt_(opt),
        controller_(controller),
        pp_(wire::make_participant(opt.domain, opt.lease_s)),
        t_cmd_(wire::make_topic(pp_.get(), TopicKind::kCommand)),
        t_frame_(wire::make_topic(pp_.get(), TopicKind::kFrame)),
        t_hello_(wire::make_topic(pp_.get(), TopicKind::kHello)),
        frames_(wire::make_reader(pp_.get(), t_frame_.get(), TopicKind::kFrame, wire::robot_partition(opt.id))),
        commands_(wire::make_writer(pp_.get(), t_cmd_.get(), TopicKind::kCommand, "")),
        // In its own partition: the world takes a hello for robot i only from partition r<i>.
        // Its USER_DATA vouches (under the run's secret) that this participant is robot id's agent, this pid.
        hello_(wire::make_writer(pp_.get(), t_hello_.get(), TopicKind::kHello, wire::robot_partition(opt.id),
                                 wire::hello_mark(wire::run_key_from_env(), opt.id, static_cast<long>(getpid()), pp_.get()))),
        // Frames count only from the run's world.
        from_world_(frames_.get(), wire::run_key_from_env(), wire::kWorldRole),
        lockstep_(s.mode == scenario::Mode::kLockstep),
        waitset_(dds_create_waitset(pp_.get()), "dds_create_waitset"),
        wake_(make_wake()),
        period_s_(s.step_ms / 1000.0 / s.time_scale) {
    write_hello();
    decision_.hold_until = 0;
  }

  ~AgentRun() {
    // Removed (waiting for a callback under way) before the state it serves goes.
    if (listening_) dds_set_listener(frames_.get(), nullptr);
  }

  AgentRun(const AgentRun&) = delete;
  AgentRun& operator=(const AgentRun&) = delete;

  int run(const std::atomic<bool>& stop);

 private:
  void write_hello() {
    std::string host = host_id();  // hostname + network namespace
    swarm_wire_AgentHello h{};
    h.robot = opt_.id;
    h.pid = static_cast<int32_t>(getpid());
    h.host = host.data();
    wire::write(hello_.get(), h);
  }

  /// Lockstep: frames are served in Cyclone's receive thread (a listener), so a
  /// wake costs no hand-over to this thread; this thread only waits for the end.
  /// Realtime: this thread serves them, between the decisions its clock makes.
  dds_entity_t make_wake() {
    const dds_entity_t wake = wire::check(
        lockstep_ ? dds_create_guardcondition(pp_.get()) : dds_create_readcondition(frames_.get(), DDS_ANY_STATE),
        "condition");
    wire::check(dds_waitset_attach(waitset_.get(), wake, 0), "dds_waitset_attach");
    return wake;
  }

  std::int64_t local_step(Clock::time_point t) const {
    return anchor_step_ +
           static_cast<std::int64_t>(std::floor(std::chrono::duration<double>(t - anchor_time_).count() / period_s_));
  }

  void decide(std::int64_t step) {
    Observation o = latest_;
    o.step = std::max(step, last_step_ + 1);
    o.heard.swap(heard_);
    heard_.clear();
    decision_ = controller_.step(o);
    last_step_ = o.step;
    write_command(commands_.get(), opt_.id, o.step, decision_, controller_.status());
  }

  void take_frames() {
    wire::take_each<swarm_wire_SensorFrame>(
        frames_.get(), 16, [this](const swarm_wire_SensorFrame& f, const dds_sample_info_t& info) { on_frame(f, info); });
  }

  void on_frame(const swarm_wire_SensorFrame& f, const dds_sample_info_t& info) {
    if (!info.valid_data || done_) return;
    if (!from_world_.accepts(info)) return;
    world_seen_ = true;
    if (f.robot != opt_.id) return;  // not ours: partitions should make this impossible
    if (f.stop) {
      done_ = true;
      return;
    }
    Observation o = observation_from(f);
    if (lockstep_) {
      answer_lockstep(f, o);
    } else {
      anchor_realtime(f, std::move(o));
    }
  }

  void answer_lockstep(const swarm_wire_SensorFrame& f, const Observation& o) {
    if (!f.answer) return;
    if (f.step < last_step_) {
      // A frame of a step already answered, delivered again (seen under a
      // loaded scheduler: a robot's answers for some 30 old steps reached
      // the world late, as "unexpected command", and the run's records
      // differed). Stepping the controller on it would change what it
      // decides next: ignore it; the world drops the stale answer anyway.
      spdlog::warn("robot_agent {}: ignored a frame for step {} after step {} (delivered again)", opt_.id, f.step,
                   last_step_);
      return;
    }
    if (f.step == last_step_) {
      // The world asks again (its copy of our answer was lost): answer the same, do not step twice.
      write_command(commands_.get(), opt_.id, last_step_, decision_, controller_.status());
      return;
    }
    decision_ = controller_.step(o);
    last_step_ = o.step;
    write_command(commands_.get(), opt_.id, o.step, decision_, controller_.status());
  }

  /// Realtime: the agent's own clock, anchored at each frame; it decides at its
  /// own hold_until or when a watched sensor changes.
  void anchor_realtime(const swarm_wire_SensorFrame& f, Observation o) {
    const bool changed = !have_anchor_ ||
                         ((decision_.wake_mask & kWakeIrLeft) && o.ir_left != latest_.ir_left) ||
                         ((decision_.wake_mask & kWakeIrRight) && o.ir_right != latest_.ir_right) ||
                         ((decision_.wake_mask & kWakeIrBack) && o.ir_back != latest_.ir_back) ||
                         ((decision_.wake_mask & kWakeLight) && o.lit != latest_.lit);
    anchor_step_ = f.step;
    anchor_time_ = Clock::now();
    have_anchor_ = true;
    for (auto& m : o.heard) heard_.push_back(std::move(m));
    o.heard.clear();
    latest_ = std::move(o);
    if (changed) decide(f.step);
  }

  void serve_frames() {
    std::lock_guard<std::mutex> lock(serving_);
    if (!listener_error_.empty()) return;
    try {
      take_frames();
    } catch (const std::exception& e) {
      listener_error_ = e.what();  // exceptions never cross the callback
    }
    if (done_ || !listener_error_.empty()) dds_set_guardcondition(wake_, true);
  }

  static void on_data(dds_entity_t, void* arg) { static_cast<AgentRun*>(arg)->serve_frames(); }

  /// Lockstep: frames are served by a listener on the frame reader.
  void listen() {
    std::unique_ptr<dds_listener_t, decltype(&dds_delete_listener)> l(dds_create_listener(this), &dds_delete_listener);
    dds_lset_data_available(l.get(), &AgentRun::on_data);
    wire::check(dds_set_listener(frames_.get(), l.get()), "dds_set_listener");
    listening_ = true;
    serve_frames();  // what arrived before the listener was set
  }

  dds_duration_t wait_timeout() const {
    dds_duration_t timeout = DDS_SECS(1);
    if (!lockstep_ && have_anchor_) {
      const auto due = anchor_time_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                          static_cast<double>(decision_.hold_until - anchor_step_) * period_s_));
      const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(due - Clock::now()).count();
      timeout = std::max<dds_duration_t>(0, std::min<dds_duration_t>(left, DDS_SECS(1)));
    }
    return timeout;
  }

  /// True once the world, seen before, has been unmatched for a grace period.
  bool world_gone() {
    if (!world_seen_ || done_) return false;
    dds_subscription_matched_status_t st;
    wire::check(dds_get_subscription_matched_status(frames_.get(), &st), "matched status");
    // Gone for good only after a grace period: a lease can lapse on a starved host.
    if (st.current_count > 0) {
      unmatched_ = false;
    } else if (!unmatched_) {
      unmatched_ = true;
      unmatched_since_ = Clock::now();
    }
    return unmatched_ && Clock::now() - unmatched_since_ > std::chrono::seconds(10);
  }

  void report() const {
    if (from_world_.rejected() > 0) {
      // Read by the launcher into summary.json's rejected_messages.
      std::fprintf(stderr, "robot_agent %d: rejected_messages swarm_frame %llu\n", opt_.id,
                   static_cast<unsigned long long>(from_world_.rejected()));
    }
    if (!lockstep_ && !latencies_us().empty()) {
      // One line for the latency benchmark (tests/bench/bench.sh latency).
      std::string line = "radio_latency_us ";
      char buf[32];
      for (float v : latencies_us()) {
        std::snprintf(buf, sizeof buf, "%.0f,", static_cast<double>(v));
        line += buf;
      }
      std::fprintf(stderr, "robot_agent %d: %s\n", opt_.id, line.c_str());
    }
  }

  const AgentOptions& opt_;
  Brain& controller_;
  Entity pp_;
  Entity t_cmd_;
  Entity t_frame_;
  Entity t_hello_;
  Entity frames_;
  Entity commands_;
  Entity hello_;
  wire::SenderCheck from_world_;
  const bool lockstep_;
  Entity waitset_;
  const dds_entity_t wake_;
  const double period_s_;
  // Written by the frame listener in lockstep, read here.
  std::atomic<bool> world_seen_{false};
  std::atomic<bool> done_{false};
  Observation latest_;
  std::vector<Message> heard_;
  std::int64_t anchor_step_ = 0;
  Clock::time_point anchor_time_ = Clock::now();
  std::int64_t last_step_ = -1;
  Decision decision_;
  bool have_anchor_ = false;
  bool unmatched_ = false;
  Clock::time_point unmatched_since_{};
  std::mutex serving_;
  std::string listener_error_;
  bool listening_ = false;
};

int AgentRun::run(const std::atomic<bool>& stop) {
  if (lockstep_) listen();
  while (!stop && !done_) {
    dds_attach_t xs[1];
    wire::check(dds_waitset_wait(waitset_.get(), xs, 1, wait_timeout()), "dds_waitset_wait");
    std::unique_lock<std::mutex> lock(serving_);
    if (!listener_error_.empty()) throw std::runtime_error(listener_error_);
    if (!lockstep_) take_frames();
    lock.unlock();
    if (!lockstep_ && have_anchor_ && !done_) {
      const auto now_step = local_step(Clock::now());
      if (now_step >= decision_.hold_until) decide(now_step);
    }
    if (world_gone()) {
      spdlog::warn("robot_agent {}: the world is gone; stopping", opt_.id);
      return 1;
    }
  }
  report();
  return 0;
}

}  // namespace

int run_agent(const scenario::Scenario& s, const AgentOptions& opt, Brain& controller, const std::atomic<bool>& stop) {
  AgentRun agent(s, opt, controller);
  return agent.run(stop);
}

}  // namespace swarm::agent
