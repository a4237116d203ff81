#include "world_server/core/stepper.hpp"

#include <algorithm>
#include <sstream>
#include <utility>

#include "common/assert.hpp"
#include "world_server/core/lockstep.hpp"

namespace swarm::world {
namespace {

/// A number as printf's %g prints it (six significant digits, no trailing zeros).
std::string g(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

/// Robot i's partition (the wire's robot_partition: robot i writes its hello there only).
std::string partition_of_robot(int robot) {
  std::string p = "r";
  p += std::to_string(robot);
  return p;
}

}  // namespace

Stepper::Stepper(World& world, const scenario::Scenario& s, int shard_size, StepperOptions opt, double now_s)
    : world_(world),
      s_(s),
      opt_(std::move(opt)),
      n_(world.size()),
      shard_size_(std::max(1, shard_size)),
      lockstep_(s.mode == scenario::Mode::kLockstep),
      // Realtime: a frame at least this often keeps each agent's clock anchored.
      heartbeat_(opt_.defer_deliveries ? 5 * s.cadence : s.cadence),
      period_s_(s.step_ms / 1000.0 / s.time_scale),
      startup_from_s_(now_s),
      members_(static_cast<std::size_t>(n_)),
      seed_determined_(lockstep_),
      given_up_(static_cast<std::size_t>(n_), 0),
      waiting_(static_cast<std::size_t>(n_), 0),
      answered_(static_cast<std::size_t>(n_)),
      last_frame_(static_cast<std::size_t>(n_)),
      next_fault_index_(static_cast<int>(s.faults.size())) {}

std::size_t Stepper::index(int robot) const {
  SWARM_ASSERT(robot >= 0 && robot < n_);
  return static_cast<std::size_t>(robot);
}

bool Stepper::in_shard(int robot, std::size_t shard) const {
  return robot >= 0 && robot < n_ && static_cast<std::size_t>(robot / shard_size_) == shard;
}

bool Stepper::live(int robot) const {
  const auto& m = members_[index(robot)];
  return m.present && !m.gone;
}

int Stepper::live_count() const {
  return static_cast<int>(std::count_if(members_.begin(), members_.end(), [](const Member& m) { return m.present && !m.gone; }));
}

long Stepper::pid(int robot) const { return members_[index(robot)].pid; }
const ParticipantId& Stepper::participant(int robot) const { return members_[index(robot)].participant; }
bool Stepper::waiting(int robot) const { return waiting_[index(robot)] != 0; }

bool Stepper::local_process_alive(int robot) const {
  const auto& m = members_[index(robot)];
  if (m.pid <= 0 || m.host != opt_.this_host || !opt_.process_exists) return false;
  return opt_.process_exists(m.pid);
}

bool Stepper::excused(int robot, double now_s) const {
  if (world_.frozen(robot)) return true;
  auto it = thawed_at_.find(robot);
  return it != thawed_at_.end() && now_s - it->second < opt_.thaw_excuse_s;
}

// ------------------------------------------------------ the one entry point

Actions Stepper::on(Input in, double now_s) {
  Actions out;
  if (auto* h = std::get_if<input::HelloRead>(&in)) {
    const Frame* resend = nullptr;
    out.hello_taken = on_hello(h->shard, h->hello, &resend) != HelloVerdict::kRejected;
    if (resend) out.frames.push_back(*resend);
  } else if (auto* g = std::get_if<input::HelloGone>(&in)) {
    on_hello_gone(g->robot, g->disposed_by_other, now_s);
  } else if (auto* e = std::get_if<ProcessExit>(&in)) {
    on_exit(*e);
  } else if (auto* c = std::get_if<input::CommandRead>(&in)) {
    on_command(c->shard, std::move(c->command), c->writer);
  } else if (auto* r = std::get_if<input::Reached>(&in)) {
    on_reached(r->robot);
  } else if (auto* f = std::get_if<input::LiveFault>(&in)) {
    live_fault(*f, out);
  } else if (auto* w = std::get_if<input::ForeignWriter>(&in)) {
    world_.add_event(Event{world_.step(), "foreign_writer", -1, std::move(w->detail)});
  } else {
    return tick(now_s);
  }
  return out;
}

void Stepper::live_fault(const input::LiveFault& f, Actions& out) {
  if (!f.from_cli) {
    // Neither applied nor answered: a row for the first 20, then only the count (the edge's).
    if (++faults_refused_ <= 20) {
      world_.add_event(Event{world_.step(), "message_rejected", -1,
                             "swarm_fault: a fault command from participant " + f.sender +
                                 " without swarm fault's mark for this run; not applied"});
    }
    return;
  }
  out.replies.push_back({f.seq, take_live_fault(world_, f.yaml, n_, next_fault_index_)});
}

/// The lockstep sequence (README "lockstep"): every poll_interval steps the
/// hellos, foreign writers and live faults are read and lapsed leases checked;
/// the step's faults begin; restarts asked are waited for; the due robots are
/// woken; their answers (or a hung robot's kill) release the barrier; the
/// answers take effect in robot id order; a snapshot if due; the world moves
/// on at the next Tick, once the edge has had its look (kStepped).
Actions Stepper::tick(double now_s) {
  SWARM_ASSERT(lockstep_ && started_);
  using Next = Actions::Next;
  Actions out;
  auto next = [&](Next n) {
    out.next = n;
    return out;
  };
  auto begin = [&] {
    auto orders = begin_step(now_s);
    out.orders.insert(out.orders.end(), orders.begin(), orders.end());
    phase_ = Phase::kRestarts;
  };
  for (;;) {
    switch (phase_) {
      case Phase::kStepped:
        advance();
        phase_ = Phase::kStep;
        continue;
      case Phase::kStep:
        if (world_.step() >= s_.steps) return next(Next::kOver);
        if (poll_turn()) {
          phase_ = Phase::kPolled;
          return next(Next::kPoll);
        }
        begin();
        continue;
      case Phase::kPolled:
        check_lapsed(now_s);
        begin();
        continue;
      case Phase::kRestarts:
        // A restarted robot rejoins at the step it was restarted at.
        if (restarts_pending()) {
          phase_ = Phase::kRejoining;
          return next(Next::kRejoin);
        }
        out.woken = wake_due(now_s);
        phase_ = Phase::kBarrier;
        break;
      case Phase::kRejoining:
        out.reach = rejoin_candidates();
        phase_ = Phase::kReaching;
        if (!out.reach.empty()) return next(Next::kReach);
        continue;
      case Phase::kReaching:
        check_restarts(now_s);
        phase_ = Phase::kRestarts;
        if (restarts_pending()) return next(Next::kWait);
        continue;
      case Phase::kBarrier:
        // Back from waiting for answers.
        check_lapsed(now_s);
        for (const auto& o : check_hung(now_s)) out.orders.push_back(o);
        break;
    }
    // kBarrier, just woken or back from a wait.
    if (!barrier_done()) return next(Next::kAnswers);
    finish_barrier();
    if (snapshot_due()) out.snapshot = world_.drain_events();
    phase_ = Phase::kStepped;
    return next(Next::kStepped);
  }
}

// ---------------------------------------------------------------- membership

Stepper::HelloVerdict Stepper::on_hello(std::size_t shard, const Hello& h, const Frame** resend) {
  if (resend) *resend = nullptr;
  if (!h.vouched) {
    // Not from a process the launcher started: a hijack (e.g. durable hellos written before the run began).
    reject("swarm_hello", "hello for robot " + std::to_string(h.robot) + " (pid " + std::to_string(h.pid) + ", host " +
                              h.host + ") from a participant the launcher did not vouch for");
    return HelloVerdict::kRejected;
  }
  if (!in_shard(h.robot, shard)) {
    reject("swarm_hello", "hello from robot id " + std::to_string(h.robot) + ", not in the run or not in this shard");
    return HelloVerdict::kRejected;
  }
  // Robot i says hello in partition r<i> only: with DDS Security only robot
  // i's credentials may write there, which binds the id to them.
  if (h.partition != partition_of_robot(h.robot)) {
    reject("swarm_hello", "hello for robot " + std::to_string(h.robot) + " written in partition '" + h.partition + "'");
    return HelloVerdict::kRejected;
  }
  auto& m = members_[index(h.robot)];
  if (!m.present) {
    m = Member{true, false, h.pid, h.host, h.participant};
    world_.add_event(Event{world_.step(), "agent_joined", h.robot, "pid=" + std::to_string(h.pid) + " host=" + h.host});
    ++present_;
    return HelloVerdict::kJoined;
  }
  if (m.gone && m.participant == h.participant) {
    // The same process again: its lease had expired (a starved host), now it is back.
    m.gone = false;
    const Frame* f = back(h.robot, "same process (pid " + std::to_string(h.pid) + ") after its lease expired");
    if (resend) *resend = f;
    return HelloVerdict::kBack;
  }
  if (m.participant != h.participant && world_.awaiting_restart(h.robot)) {
    // A fresh process for a robot the world asked to be restarted.
    m = Member{true, false, h.pid, h.host, h.participant};
    world_.add_event(Event{world_.step(), "agent_joined", h.robot, "restart pid=" + std::to_string(h.pid) + " host=" + h.host});
    rejoined_.push_back(h.robot);
    return HelloVerdict::kRejoined;
  }
  if (m.participant != h.participant) {
    reject("swarm_hello", "second agent claims robot " + std::to_string(h.robot));
    return HelloVerdict::kClaimed;
  }
  return HelloVerdict::kRepeat;
}

const Frame* Stepper::back(int robot, const std::string& detail) {
  if (!started_) return nullptr;
  if (lapsed_.erase(robot)) {
    // Anything written while it was unmatched is lost: its frame goes again.
    const auto& f = last_frame_[index(robot)];
    return lockstep_ && f && world_.alive(robot) ? &*f : nullptr;
  }
  if (!world_.alive(robot)) world_.revive(robot, detail);
  return nullptr;
}

void Stepper::on_hello_gone(int robot, bool disposed_by_other, double now_s) {
  auto& m = members_[index(robot)];
  if (disposed_by_other) {
    // A dispose while the robot's own hello writer is still there came from
    // someone else (the robot's own dispose comes as its writer goes).
    reject("swarm_hello", "dispose of robot " + std::to_string(robot) + "'s hello by another process");
    return;
  }
  if (!m.present || m.gone) return;
  m.gone = true;
  lose(robot, now_s);
}

void Stepper::lose(int robot, double now_s) {
  // Before the first step a lost lease only means "not ready yet".
  if (!started_ || !world_.alive(robot)) return;
  const bool excuse = excused(robot, now_s);
  const bool local = local_process_alive(robot);
  if (!lockstep_ && !excuse && local) {
    // Realtime: a robot silent for longer than its lease is not counted alive,
    // whatever stopped it; if the same process comes back, so does the robot.
    world_.kill(robot, "silent for longer than its lease (its process still runs)");
    decided_on_wall_clock();
    return;
  }
  if (excuse || local) {
    // A starved host let the lease lapse: wait for the process, do not kill the robot.
    if (lapsed_.insert(robot).second) world_.add_event(Event{world_.step(), "lease_lapsed", robot, "process still runs"});
    return;
  }
  world_.kill(robot, "agent process lost");
  decided_on_wall_clock();
}

void Stepper::check_lapsed(double now_s) {
  for (auto it = lapsed_.begin(); it != lapsed_.end();) {
    if (excused(*it, now_s) || local_process_alive(*it)) {
      ++it;
      continue;
    }
    world_.kill(*it, "agent process lost");
    decided_on_wall_clock();
    it = lapsed_.erase(it);
  }
}

void Stepper::on_exit(const ProcessExit& e) {
  if (!started_) {
    // A report about a process that is not the one that said hello is stale.
    if (e.robot < 0 || e.robot >= n_ || given_up_[index(e.robot)]) return;
    if (pid(e.robot) != 0 && pid(e.robot) != e.pid) return;
    give_up(e.robot, "agent process (pid " + std::to_string(e.pid) + ") exited with code " + std::to_string(e.code) +
                         " before the run started");
    return;
  }
  // After the start only a restart's fresh process matters: dead before it was back.
  const auto from = restart_from_pid_.find(e.robot);
  if (!restart_asked_.count(e.robot) || from == restart_from_pid_.end() || e.pid == from->second) return;
  world_.add_event(Event{world_.step(), "restart_failed", e.robot,
                         "the fresh process (pid " + std::to_string(e.pid) + ") exited with code " +
                             std::to_string(e.code) + " before it was back"});
  restart_asked_.erase(e.robot);
  rejoining_.erase(e.robot);
  decided_on_wall_clock();
}

bool Stepper::owns(std::size_t shard, int robot, const std::function<ParticipantId()>& writer_participant) const {
  if (!in_shard(robot, shard)) return false;
  const auto& m = members_[index(robot)];
  return m.present && writer_participant() == m.participant;
}

void Stepper::on_command(std::size_t shard, Command c, const std::function<ParticipantId()>& writer_participant) {
  if (!owns(shard, c.robot, writer_participant)) {
    reject("swarm_command", "command claims robot " + std::to_string(c.robot) + " from another process or outside the run");
    return;
  }
  if (auto why = world_.validate(c); !why.empty()) {
    reject("swarm_command", "malformed command from robot " + std::to_string(c.robot) + ": " + why);
    return;
  }
  if (!world_.alive(c.robot)) return;
  if (!lockstep_) {
    for (int j : world_.apply(c)) reached_.push_back(j);
    return;
  }
  const auto r = index(c.robot);
  if (!waiting_[r] || c.step != world_.step() || c.hold_until <= c.step) {
    drop("unexpected command from robot " + std::to_string(c.robot) + " for step " + std::to_string(c.step));
    return;
  }
  answered_[r] = std::move(c);
  waiting_[r] = 0;
}

// ------------------------------------------------------------------ start-up

void Stepper::give_up(int robot, const std::string& why) {
  SWARM_ASSERT(!started_ && !given_up_[index(robot)]);
  given_up_[index(robot)] = 1;
  ++given_up_count_;
  world_.kill(robot, why);
  decided_on_wall_clock();
}

Stepper::StartupStatus Stepper::startup(double now_s, const std::vector<char>& reads_frames, const Peers& peers,
                                        bool stopping) {
  SWARM_ASSERT(!started_ && reads_frames.size() == members_.size());
  StartupStatus out;
  // The launchers too (at least one), so that process faults reach them.
  const bool others = peers.monitor && peers.launchers > 0;
  std::vector<int> missing;
  for (int i = 0; i < n_; ++i) {
    if (given_up_[index(i)]) continue;
    if (!live(i) || !reads_frames[index(i)]) missing.push_back(i);
  }
  if (given_up_count_ == n_) {
    out.state = Startup::kFailed;
    out.message = "every agent exited before the run started (see agents.log)";
    return out;
  }
  if (others && missing.empty()) {
    start(now_s, out);
    return out;
  }
  if (stopping) return out;
  if (now_s - startup_from_s_ <= opt_.startup_timeout_s) return out;
  if (!others || static_cast<int>(missing.size()) + given_up_count_ == n_) {
    out.state = Startup::kFailed;
    // Which role the start-up waited for, so that the line says what lagged.
    std::string lagging;
    const auto lag = [&](const std::string& who) { lagging += (lagging.empty() ? "" : ", ") + who; };
    if (!missing.empty()) lag(std::to_string(missing.size()) + " agent" + (missing.size() == 1 ? "" : "s") + " not ready");
    if (!peers.monitor) lag("the monitor");
    if (peers.launchers == 0) lag("the launcher");
    out.message = "start-up timed out after " + g(opt_.startup_timeout_s) + " s: " + std::to_string(present_) + " of " +
                  std::to_string(n_) + " agents joined, monitor " + (peers.monitor ? "present" : "absent") +
                  ", launchers " + std::to_string(peers.launchers) + "; lagging: " + lagging;
    return out;
  }
  for (int i : missing) {
    give_up(i, "not ready within the start-up timeout of " + g(opt_.startup_timeout_s) + " s");
    out.orders.push_back(ProcessOrder{i, ProcessOrder::Action::kKill});  // it must not join later
  }
  start(now_s, out);
  return out;
}

void Stepper::start(double now_s, StartupStatus& out) {
  started_ = true;
  next_tick_s_ = now_s;
  world_.add_event(run_started_event(s_, n_));
  out.state = Startup::kStarted;
}

// ---------------------------------------------------------------- every step

bool Stepper::poll_turn() {
  if (world_.step() < next_poll_) return false;
  next_poll_ = world_.step() + (lockstep_ ? 100 : 10);
  return true;
}

std::vector<ProcessOrder> Stepper::begin_step(double now_s) {
  SWARM_ASSERT(started_);
  auto orders = world_.begin_step();
  for (const auto& o : orders) {
    if (o.action == ProcessOrder::Action::kCont) thawed_at_[o.robot] = now_s;
    if (o.action == ProcessOrder::Action::kRestart) {
      restart_asked_[o.robot] = now_s;
      restart_from_pid_[o.robot] = pid(o.robot);
    }
  }
  return orders;
}

bool Stepper::snapshot_due() const { return world::snapshot_due(s_, world_.step()); }

void Stepper::advance() {
  SWARM_ASSERT(due_.empty());
  world_.advance();
  if (!lockstep_) {
    reached_.clear();  // this step's frames went out at the tick
    next_tick_s_ += period_s_;
  }
}

// ------------------------------------------------------------------ restarts

std::vector<int> Stepper::rejoin_candidates() {
  rejoining_.insert(rejoined_.begin(), rejoined_.end());
  rejoined_.clear();
  return {rejoining_.begin(), rejoining_.end()};
}

void Stepper::on_reached(int robot) {
  SWARM_ASSERT(rejoining_.count(robot) == 1);
  lapsed_.erase(robot);
  restart_asked_.erase(robot);
  world_.revive(robot, "restarted");
  rejoining_.erase(robot);
}

void Stepper::check_restarts(double now_s) {
  for (auto it = restart_asked_.begin(); it != restart_asked_.end();) {
    if (!world_.awaiting_restart(it->first)) {
      it = restart_asked_.erase(it);
    } else if (now_s - it->second > opt_.restart_timeout_s) {
      world_.add_event(Event{world_.step(), "restart_failed", it->first,
                             "no fresh process within " + g(opt_.restart_timeout_s) + " s"});
      decided_on_wall_clock();
      it = restart_asked_.erase(it);
    } else {
      ++it;
    }
  }
}

// ---------------------------------------------------------- lockstep barrier

const std::vector<int>& Stepper::wake_due(double now_s) {
  SWARM_ASSERT(lockstep_ && started_ && due_.empty());
  for (auto& f : due_frames(world_)) {
    const auto i = index(f.robot);
    SWARM_ASSERT(!waiting_[i] && !answered_[i]);
    due_.push_back(f.robot);
    last_frame_[i] = std::move(f);
    waiting_[i] = 1;
  }
  asked_at_s_ = now_s;
  return due_;
}

const Frame& Stepper::frame(int robot) const {
  const auto& f = last_frame_[index(robot)];
  SWARM_ASSERT(f.has_value());
  return *f;
}

bool Stepper::barrier_done() const {
  return std::none_of(due_.begin(), due_.end(), [&](int i) { return waiting_[index(i)] && world_.alive(i); });
}

std::vector<ProcessOrder> Stepper::check_hung(double now_s) {
  // An agent not excused (frozen on purpose, or just thawed) that has not
  // answered within answer_timeout is hung: robot_hung, its process killed by
  // order, and the run goes on without it. A lapsed lease of a live process is
  // waited for, but no longer than this.
  std::vector<ProcessOrder> orders;
  if (now_s - asked_at_s_ < s_.answer_timeout) return orders;
  for (int i : due_) {
    if (!waiting_[index(i)] || !world_.alive(i) || excused(i, now_s)) continue;
    world_.add_event(Event{world_.step(), "robot_hung", i, "no answer within answer_timeout " + g(s_.answer_timeout) + " s"});
    orders.push_back(ProcessOrder{i, ProcessOrder::Action::kKill});
    lapsed_.erase(i);
    world_.kill(i, "hung");
    decided_on_wall_clock();
  }
  return orders;
}

void Stepper::finish_barrier() {
  SWARM_ASSERT(lockstep_);
  apply_answers(world_, due_, answered_);
  for (int i : due_) waiting_[index(i)] = 0;
  due_.clear();
}

// ------------------------------------------------------------------ realtime

std::vector<Frame> Stepper::tick_frames() {
  SWARM_ASSERT(!lockstep_ && started_);
  std::vector<Frame> frames;
  for (int i = 0; i < n_; ++i) {
    if (world_.needs_frame(i, heartbeat_, opt_.defer_deliveries)) frames.push_back(world_.take_frame(i));
  }
  world_.count_wake(frames.size());
  return frames;
}

std::vector<Frame> Stepper::delivery_frames() {
  SWARM_ASSERT(!lockstep_ && started_);
  std::sort(reached_.begin(), reached_.end());
  reached_.erase(std::unique(reached_.begin(), reached_.end()), reached_.end());
  std::vector<Frame> frames;
  for (int j : reached_) {
    if (world_.has_pending(j) && world_.needs_frame(j, heartbeat_, opt_.defer_deliveries)) frames.push_back(world_.take_frame(j));
  }
  world_.count_wake(frames.size());
  reached_.clear();
  return frames;
}

// ----------------------------------------------------------------------- end

void Stepper::end(bool interrupted) {
  if (phase_ == Phase::kBarrier) finish_barrier();  // a stop in the barrier: the answers so far take effect
  if (phase_ == Phase::kStepped) advance();
  phase_ = Phase::kStep;
  world_.add_event(run_ended_event(world_.step(), interrupted, dropped_));
}

std::vector<Frame> Stepper::final_frames() {
  std::vector<Frame> frames;
  for (int i = 0; i < n_; ++i) {
    if (world_.alive(i)) frames.push_back(world_.take_frame(i));
  }
  return frames;
}

// ---------------------------------------------------------------- accounting

void Stepper::drop(const std::string& why) {
  ++dropped_;
  // The first few are worth a row each; past that the count tells the story.
  if (drop_events_ < 20) {
    world_.add_event(Event{world_.step(), "message_dropped", -1, why});
    ++drop_events_;
  }
}

void Stepper::reject(const char* topic, const std::string& why) {
  ++rejected_[topic];
  if (drop_events_ < 20) {
    world_.add_event(Event{world_.step(), "message_rejected", -1, std::string(topic) + ": " + why});
    ++drop_events_;
  }
}

}  // namespace swarm::world
