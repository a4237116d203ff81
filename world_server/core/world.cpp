#include "world_server/core/world.hpp"

#include "common/wire_codes.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "common/numbers.hpp"

namespace swarm::world {
namespace {

using scenario::derive_seed;
using scenario::kActuator;
using scenario::kPlacement;
using scenario::kRadio;
using scenario::kSensor;
using scenario::Fault;
using scenario::FaultKind;
using Action = ProcessOrder::Action;

bool connected(const std::vector<Pose>& poses, double range) {
  const std::size_t n = poses.size();
  if (n == 0) return true;
  std::vector<char> seen(n, 0);
  std::vector<std::size_t> stack{0};
  seen[0] = 1;
  std::size_t count = 1;
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    for (std::size_t j = 0; j < n; ++j) {
      if (!seen[j] && (poses[i].position - poses[j].position).norm() <= range) {
        seen[j] = 1;
        ++count;
        stack.push_back(j);
      }
    }
  }
  return count == n;
}

}  // namespace

std::vector<Pose> random_start(const scenario::Scenario& s, std::mt19937_64& rng) {
  const double radius = s.effective_start_radius();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    std::vector<Pose> poses;
    int tries = 0;
    while (static_cast<int>(poses.size()) < s.robots && tries < 100000) {
      ++tries;
      const double r = radius * std::sqrt(unit(rng));
      const double a = 2.0 * kPi * unit(rng);
      Pose p;
      p.position = {r * std::cos(a), r * std::sin(a)};
      bool overlaps = false;
      for (const auto& q : poses) {
        if ((q.position - p.position).norm() < 2.0 * s.body_radius + 0.1) {
          overlaps = true;
          break;
        }
      }
      if (overlaps) continue;
      p.theta = 2.0 * kPi * unit(rng) - kPi;
      poses.push_back(p);
    }
    if (static_cast<int>(poses.size()) == s.robots && connected(poses, s.comm_range)) return poses;
  }
  throw std::runtime_error("no connected, non-overlapping start found in a disc of radius " +
                           std::to_string(radius) + " (set start_radius)");
}

World::World(const scenario::Scenario& s)
    : s_(s), radio_rng_(derive_seed(s.seed, kRadio)) {
  if (!s_.initial_poses.empty()) {
    for (const auto& p : s_.initial_poses) poses_.push_back(Pose{{p.x, p.y}, p.theta_rad});
  } else {
    std::mt19937_64 rng(derive_seed(s_.seed, kPlacement));
    poses_ = random_start(s_, rng);
  }
  physics_ = std::make_unique<Physics>(PhysicsParams{s_.body_radius, 1.0}, poses_, s_.obstacles);
  for (std::size_t i = 0; i < poses_.size(); ++i) poses_[i] = physics_->pose(static_cast<int>(i));
  robots_.resize(poses_.size());
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    robots_[i].actuator_rng.seed(derive_seed(s_.seed, kActuator, i));
    robots_[i].sensor_rng.seed(derive_seed(s_.seed, kSensor, i));
  }
  faults_ = FaultEngine(size(), s_.seed, s_.comm_range);
  for (const auto& f : s_.faults) schedule(f);
  read_sensors();
}

int World::alive_count() const {
  return static_cast<int>(std::count_if(robots_.begin(), robots_.end(), [](const Robot& r) { return r.alive; }));
}

std::vector<int> World::due() const {
  std::vector<int> out;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const Robot& r = robots_[i];
    if (!r.alive || faults_.frozen(static_cast<int>(i))) continue;
    if (s_.wake_every_step || !r.ever_sent || step_ >= r.hold_until || sensors_changed(r)) out.push_back(static_cast<int>(i));
  }
  return out;
}

bool World::sensors_changed(const Robot& r) const {
  using namespace swarm::wire;  // the wake bits (common/wire_codes.hpp)
  const std::uint8_t m = r.wake_mask;
  return ((m & kWakeIrLeft) && r.ir.front_left != r.sent_ir.front_left) ||
         ((m & kWakeIrRight) && r.ir.front_right != r.sent_ir.front_right) ||
         ((m & kWakeIrBack) && r.ir.back != r.sent_ir.back) || ((m & kWakeLight) && r.lit != r.sent_lit);
}

bool World::needs_frame(int i, std::int64_t heartbeat, bool defer, std::int64_t margin) const {
  const Robot& r = robots_[static_cast<std::size_t>(i)];
  if (!r.alive || faults_.frozen(i)) return false;
  if (!r.ever_sent || sensors_changed(r) || step_ - r.sent_step >= heartbeat) return true;
  if (r.pending.empty()) return false;
  return !defer || step_ >= r.hold_until - margin;
}

Frame World::take_frame(int i) {
  Robot& r = robots_[static_cast<std::size_t>(i)];
  Frame f;
  f.robot = i;
  f.step = step_;
  f.ir = r.ir;
  f.lit = r.lit;
  f.odometry_left = r.odo_left;
  f.odometry_right = r.odo_right;
  f.deliveries.swap(r.pending);
  if (f.deliveries.size() > 1 && faults_.radio()) {
    FaultEntry* e = faults_.delay_for(i);
    if (e != nullptr && e->f.reorder) std::shuffle(f.deliveries.begin(), f.deliveries.end(), e->rng);
  }
  r.sent_ir = r.ir;
  r.sent_lit = r.lit;
  r.ever_sent = true;
  r.sent_step = step_;
  return f;
}

std::string World::validate(const Command& c) const {
  if (c.robot < 0 || c.robot >= size()) return "robot id " + std::to_string(c.robot) + " is not in the run";
  if (!std::isfinite(c.left) || !std::isfinite(c.right)) return "wheel speed is not finite";
  // Box2D moves at most 2 units a step; anything near that is no robot's command.
  if (std::abs(c.left) > 1.0 || std::abs(c.right) > 1.0) return "wheel speed above 1 unit per step";
  if (static_cast<int>(c.motion) > 3) return "unknown motion kind";
  if (c.broadcast) {
    if (c.broadcast->sender != c.robot) return "broadcast sender differs from the commanding robot";
    if (static_cast<int>(c.broadcast->neighbours.size()) > size()) return "neighbour list longer than the swarm";
    for (int n : c.broadcast->neighbours) {
      if (n < 0 || n >= size()) return "neighbour id " + std::to_string(n) + " is not in the run";
    }
    if (c.broadcast->tfs.size() > 1000) return "transcription-factor vector longer than 1000";
    for (float v : c.broadcast->tfs) {
      if (!std::isfinite(v)) return "transcription factor is not finite";
    }
  }
  return {};
}

std::vector<int> World::apply(const Command& c) {
  Robot& r = robots_[static_cast<std::size_t>(c.robot)];
  if (!r.alive) return {};
  std::vector<int> reached;
  if (s_.readings.actuator_noise == scenario::ActuatorNoise::kPerManoeuvre && s_.noise.actuator > 0.0 &&
      (c.left != r.command.left || c.right != r.command.right)) {
    // A new manoeuvre: one error on its distance and one on its angle, kept until the wheels change.
    std::uniform_real_distribution<double> err(-s_.noise.actuator, s_.noise.actuator);
    r.manoeuvre_v_err = err(r.actuator_rng);
    r.manoeuvre_w_err = err(r.actuator_rng);
  }
  r.command = c;
  r.hold_until = c.hold_until;
  r.wake_mask = c.wake_mask;
  if (c.broadcast && faults_.radio()) {
    reached = broadcast_with_faults(c);
  } else if (c.broadcast) {
    const SpatialGrid& grid = comm_grid();
    const auto receivers = radio_receivers(grid, comm_points_, comm_alive_, c.robot, s_.comm_range,
                                           s_.noise.message_loss, radio_rng_, s_.readings.message_loss);
    for (int j : receivers) robots_[static_cast<std::size_t>(j)].pending.push_back(Delivery{step_, *c.broadcast});
    reached = receivers;
  }
  r.command.broadcast.reset();
  if (!reached.empty()) note_heard(c.robot, reached);
  return reached;
}

std::int64_t World::heard_window() const {
  return static_cast<std::int64_t>(s_.cadence) + std::max(0, s_.clock.max_steps);
}

void World::note_heard(int sender, const std::vector<int>& receivers) {
  const std::int64_t oldest = step_ - heard_window();
  for (int j : receivers) {
    auto& h = robots_[static_cast<std::size_t>(j)].heard;
    bool found = false;
    for (std::size_t k = 0; k < h.size();) {
      if (h[k].first == sender) {
        h[k].second = step_;
        found = true;
      } else if (h[k].second <= oldest) {  // out of the window: forget it
        h[k] = h.back();
        h.pop_back();
        continue;
      }
      ++k;
    }
    if (!found) h.emplace_back(sender, step_);
  }
}

const SpatialGrid& World::comm_grid() {
  if (!comm_grid_) {
    comm_points_ = positions();
    comm_alive_.resize(robots_.size());
    for (std::size_t i = 0; i < robots_.size(); ++i) comm_alive_[i] = robots_[i].alive ? 1 : 0;
    comm_grid_.emplace(comm_points_, s_.comm_range);
  }
  return *comm_grid_;
}

void World::kill(int i, const std::string& why) {
  Robot& r = robots_[static_cast<std::size_t>(i)];
  if (!r.alive) return;
  comm_grid_.reset();
  r.alive = false;
  r.command = Command{};
  r.command.robot = i;
  r.pending.clear();
  if (!delayed_.empty()) std::erase_if(delayed_, [i](const Delayed& d) { return d.robot == i; });
  events_.push_back(Event{step_, "robot_lost", i, why});
}

void World::revive(int i, const std::string& why) {
  Robot& r = robots_[static_cast<std::size_t>(i)];
  if (faults_.awaiting(i)) {
    faults_.set_awaiting(i, false);
    faults_.set_frozen(i, FaultEngine::kNone);  // a fresh process
  }
  if (r.alive) return;
  comm_grid_.reset();
  r.alive = true;
  r.ever_sent = false;  // due at once
  r.pending.clear();
  events_.push_back(Event{step_, "robot_back", i, why});
}

void World::advance() {
  const double wheelbase = 2.0 * s_.body_radius;
  const double p = s_.noise.actuator;
  const bool per_manoeuvre = s_.readings.actuator_noise == scenario::ActuatorNoise::kPerManoeuvre;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Robot& r = robots_[i];
    double left = r.command.left;
    double right = r.command.right;
    if (faults_.wheels() && r.alive) faults_.wheel(static_cast<int>(i), left, right);
    double v = (left + right) / 2.0;
    double w = (right - left) / wheelbase;
    if (!r.alive) v = w = 0.0;
    if (p > 0.0 && r.alive && per_manoeuvre) {
      v *= 1.0 + r.manoeuvre_v_err;
      w *= 1.0 + r.manoeuvre_w_err;
    } else if (p > 0.0 && r.alive) {
      // Relative error on the distance and on the angle travelled (robot_agent/README.md "Noise the robot lives with").
      std::uniform_real_distribution<double> err(-p, p);
      v *= 1.0 + err(r.actuator_rng);
      w *= 1.0 + err(r.actuator_rng);
    }
    physics_->drive(static_cast<int>(i), v, w);
    r.odo_left += v - w * wheelbase / 2.0;
    r.odo_right += v + w * wheelbase / 2.0;
    if (r.alive) ++r.steps[static_cast<int>(r.command.motion)];
  }
  physics_->step();
  comm_grid_.reset();
  ++step_;
  for (std::size_t i = 0; i < robots_.size(); ++i) poses_[i] = physics_->pose(static_cast<int>(i));
  release_delayed();
  read_sensors();
}

std::vector<Point> World::positions() const {
  std::vector<Point> pos(poses_.size());
  for (std::size_t i = 0; i < poses_.size(); ++i) pos[i] = poses_[i].position;
  return pos;
}

void World::read_sensors() {
  const auto pos = positions();
  const SpatialGrid grid(pos, s_.ir_range);
  const Point beacon{s_.beacon.x, s_.beacon.y};
  // readings.sensor_noise: per_reading flips with p at each step; per_decision with
  // p / cadence (p per decision period); false_positive turns an off sensor on with p.
  const auto mode = s_.readings.sensor_noise;
  const double per = mode == scenario::SensorNoise::kPerDecision ? 1.0 / s_.cadence : 1.0;
  const double ir_p = s_.noise.ir * per;
  const double light_p = s_.noise.light * per;
  const bool only_on = mode == scenario::SensorNoise::kFalsePositive;
  auto false_reading = [only_on](bool& v, double p, std::mt19937_64& rng) {
    // One draw per sensor per step whatever the reading, so the stream stays aligned.
    const bool hit = std::uniform_real_distribution<double>(0.0, 1.0)(rng) < p;
    if (hit && !(only_on && v)) v = !v;
  };
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Robot& r = robots_[i];
    if (!r.alive) continue;
    r.ir = sense_ir(static_cast<int>(i), poses_, grid, s_.ir_range, s_.body_radius, s_.obstacles);
    if (s_.noise.ir > 0.0) {
      false_reading(r.ir.front_left, ir_p, r.sensor_rng);
      false_reading(r.ir.front_right, ir_p, r.sensor_rng);
      false_reading(r.ir.back, ir_p, r.sensor_rng);
    }
    if (s_.beacon.enabled) {
      r.lit = sense_light(static_cast<int>(i), poses_, s_.body_radius, beacon, s_.obstacles);
      if (s_.noise.light > 0.0) false_reading(r.lit, light_p, r.sensor_rng);
    }
    r.raw_ir = r.ir;
    r.raw_lit = r.lit;
    if (faults_.sensors()) faults_.sense(static_cast<int>(i), r.ir, r.lit);
  }
}

std::vector<RobotTruth> World::truth() const {
  std::vector<RobotTruth> out(robots_.size());
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const Robot& r = robots_[i];
    RobotTruth& t = out[i];
    t.robot = static_cast<int>(i);
    t.pose = poses_[i];
    t.pose.theta = std::remainder(t.pose.theta, 2.0 * kPi);
    t.alive = r.alive;
    t.motion = r.alive ? r.command.motion : Motion::kStop;
    t.status = r.command.status;
    std::copy(std::begin(r.steps), std::end(r.steps), std::begin(t.steps));
    const std::int64_t oldest = step_ - heard_window();
    for (const auto& [sender, at] : r.heard) {
      if (at > oldest) t.heard.push_back(sender);
    }
    std::sort(t.heard.begin(), t.heard.end());
  }
  return out;
}

std::vector<Event> World::drain_events() {
  std::vector<Event> out;
  out.swap(events_);
  return out;
}

// ---------------------------------------------------------------- faults

void World::schedule(Fault f) { faults_.schedule(std::move(f), step_); }

std::vector<World::ProcessOrder> World::begin_step() {
  std::vector<ProcessOrder> orders;
  if (faults_.active().empty() && !faults_.has_due(step_)) return orders;
  const bool sensed = faults_.sensors();
  bool changed = false;
  for (int k = faults_.expired(step_); k >= 0; k = faults_.expired(step_)) {
    end_fault(static_cast<std::size_t>(k), orders);
    changed = true;
  }
  while (faults_.has_due(step_)) {
    auto [f, seq] = faults_.pop_due();
    start_fault(std::move(f), seq, orders);
    changed = true;
  }
  for (int k = faults_.expired(step_); k >= 0; k = faults_.expired(step_)) {  // duration 0
    end_fault(static_cast<std::size_t>(k), orders);
  }
  if (changed && (sensed || faults_.sensors())) {
    // The readings of this step were taken before the change: force them again.
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      Robot& r = robots_[i];
      if (!r.alive) continue;
      r.ir = r.raw_ir;
      r.lit = r.raw_lit;
      faults_.sense(static_cast<int>(i), r.ir, r.lit);
    }
  }
  return orders;
}

Event World::fault_event(const char* kind, const Fault& f) const {
  auto single = [](const scenario::RobotSet& s) { return !s.all && s.ids.size() == 1 ? s.ids[0] : -1; };
  int robot = -1;
  switch (f.kind) {
    case FaultKind::kLoss:
      if (f.receivers.all) robot = single(f.senders);
      else if (f.senders.all) robot = single(f.receivers);
      break;
    case FaultKind::kPartition:
    case FaultKind::kHeal:
    case FaultKind::kClear:
      break;
    default:
      robot = single(f.robots);
  }
  return Event{step_, kind, robot, "id=" + f.id + " " + f.yaml};
}

void World::start_fault(Fault f, std::uint64_t seq, std::vector<ProcessOrder>& orders) {
  events_.push_back(fault_event("fault_started", f));
  std::vector<std::uint8_t> alive(robots_.size());
  for (std::size_t i = 0; i < robots_.size(); ++i) alive[i] = robots_[i].alive ? 1 : 0;
  auto end_where = [&](auto pred) {
    for (std::size_t k = 0; k < faults_.active().size();) {
      if (pred(faults_.active()[k])) {
        end_fault(k, orders);
      } else {
        ++k;
      }
    }
  };
  switch (f.kind) {
    case FaultKind::kLoss:
    case FaultKind::kPartition:
    case FaultKind::kRange:
    case FaultKind::kDelay:
    case FaultKind::kIr:
    case FaultKind::kLight:
    case FaultKind::kWheel:
      faults_.activate(std::move(f), seq, step_, poses_, alive);
      break;
    case FaultKind::kKill: {
      std::vector<int> hit;
      for (int i = 0; i < size(); ++i) {
        if (!in_set(f.robots, i) || !robots_[static_cast<std::size_t>(i)].alive) continue;
        kill(i, "fault kill");
        orders.push_back(ProcessOrder{i, Action::kKill});
        hit.push_back(i);
      }
      if (f.duration) faults_.activate(std::move(f), seq, step_, poses_, alive).affected = std::move(hit);
      break;
    }
    case FaultKind::kRestart:
      for (int i = 0; i < size(); ++i) {
        if (in_set(f.robots, i) && !faults_.awaiting(i)) restart(i, "fault restart", orders);
      }
      break;
    case FaultKind::kFreeze: {
      std::vector<int> hit;
      for (int i = 0; i < size(); ++i) {
        if (!in_set(f.robots, i) || !robots_[static_cast<std::size_t>(i)].alive || faults_.frozen(i)) continue;
        faults_.set_frozen(i, seq);
        orders.push_back(ProcessOrder{i, Action::kStop});
        events_.push_back(Event{step_, "robot_frozen", i, "id=" + f.id});
        hit.push_back(i);
      }
      faults_.activate(std::move(f), seq, step_, poses_, alive).affected = std::move(hit);
      break;
    }
    case FaultKind::kThaw:
      for (int i = 0; i < size(); ++i) {
        if (in_set(f.robots, i) && faults_.frozen(i)) thaw(i, orders);
      }
      // A freeze entry none of whose robots is still frozen by it is over.
      end_where([&](const FaultEntry& e) {
        if (e.f.kind != FaultKind::kFreeze) return false;
        return std::none_of(e.affected.begin(), e.affected.end(), [&](int i) { return faults_.frozen_by(i) == e.seq; });
      });
      break;
    case FaultKind::kHeal:
      end_where([&](const FaultEntry& e) {
        return e.f.kind == FaultKind::kPartition && (f.target.empty() || e.f.id == f.target);
      });
      break;
    case FaultKind::kClear:
      end_where([&](const FaultEntry& e) { return e.f.id == f.target || fault_kind_name(e.f.kind) == f.target; });
      break;
  }
}

void World::end_fault(std::size_t k, std::vector<ProcessOrder>& orders) {
  FaultEntry e = faults_.remove(k);
  events_.push_back(fault_event("fault_ended", e.f));
  if (e.f.kind == FaultKind::kKill) {
    for (int i : e.affected) {
      if (!robots_[static_cast<std::size_t>(i)].alive && !faults_.awaiting(i)) restart(i, "fault kill ended", orders);
    }
  } else if (e.f.kind == FaultKind::kFreeze) {
    for (int i : e.affected) {
      if (faults_.frozen_by(i) == e.seq) thaw(i, orders);
    }
  }
}

void World::thaw(int i, std::vector<ProcessOrder>& orders) {
  faults_.set_frozen(i, FaultEngine::kNone);
  orders.push_back(ProcessOrder{i, Action::kCont});
  events_.push_back(Event{step_, "robot_thawed", i, ""});
  Robot& r = robots_[static_cast<std::size_t>(i)];
  r.pending.clear();
  r.ever_sent = false;  // due at once
}

void World::restart(int i, const std::string& why, std::vector<ProcessOrder>& orders) {
  kill(i, why);  // no-op when already dead
  faults_.set_frozen(i, FaultEngine::kNone);  // the new process is not stopped
  faults_.set_awaiting(i, true);
  orders.push_back(ProcessOrder{i, Action::kRestart});
  events_.push_back(Event{step_, "restart_requested", i, why});
}

std::vector<int> World::broadcast_with_faults(const Command& c) {
  // Like radio_receivers (same radio_rng_ draw per in-range alive candidate),
  // then the faults: partition, frozen receiver, fault losses (their own
  // generators, one pass per candidate that is neither cut nor frozen), delay.
  const SpatialGrid& grid = comm_grid();
  const int s = c.robot;
  std::vector<int> reached;
  if (comm_alive_[static_cast<std::size_t>(s)] == 0) return reached;
  const double loss = s_.noise.message_loss;
  const bool lossy = loss > 0.0;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<int> candidates;
  grid.for_each_within(s, faults_.reach(s), [&](int j) {
    if (comm_alive_[static_cast<std::size_t>(j)] != 0) candidates.push_back(j);
  });
  const bool per_broadcast = s_.readings.message_loss == scenario::MessageLoss::kPerBroadcast;
  const bool broadcast_lost = per_broadcast && lossy && uni(radio_rng_) < loss;  // the whole message
  for (int j : candidates) {
    if (!faults_.hears(s, j, poses_)) continue;
    const bool base_lost = per_broadcast ? broadcast_lost : lossy && uni(radio_rng_) < loss;
    if (faults_.cut(s, j) || faults_.frozen(j)) continue;
    const bool fault_lost = faults_.lost(s, j);
    if (base_lost || fault_lost) continue;
    reached.push_back(j);
    Delivery d{step_, *c.broadcast};
    FaultEntry* e = faults_.delay_for(j);
    if (e == nullptr) {
      robots_[static_cast<std::size_t>(j)].pending.push_back(std::move(d));
      continue;
    }
    auto release = [&] {
      std::int64_t t = step_ + 1 + std::max<std::int64_t>(0, e->f.delay);
      if (e->f.jitter > 0) t += std::uniform_int_distribution<std::int64_t>(0, e->f.jitter)(e->rng);
      return t;
    };
    const std::int64_t first = release();
    const bool twice = e->f.duplicate > 0.0 && uni(e->rng) < e->f.duplicate;
    const std::int64_t second = twice ? release() : 0;
    delayed_.push_back(Delayed{first, delayed_order_++, j, d});
    if (twice) delayed_.push_back(Delayed{second, delayed_order_++, j, std::move(d)});
  }
  return reached;
}

void World::release_delayed() {
  if (delayed_.empty()) return;
  const auto mid = std::stable_partition(delayed_.begin(), delayed_.end(),
                                         [this](const Delayed& d) { return d.release > step_; });
  std::vector<Delayed> out(std::make_move_iterator(mid), std::make_move_iterator(delayed_.end()));
  delayed_.erase(mid, delayed_.end());
  std::sort(out.begin(), out.end(), [](const Delayed& a, const Delayed& b) {
    return a.release != b.release ? a.release < b.release : a.order < b.order;
  });
  for (Delayed& d : out) {
    Robot& r = robots_[static_cast<std::size_t>(d.robot)];
    if (r.alive && !faults_.frozen(d.robot)) r.pending.push_back(std::move(d.delivery));
  }
}

}  // namespace swarm::world
