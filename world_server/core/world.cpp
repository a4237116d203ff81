#include "world_server/core/world.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace swarm::world {
namespace {

constexpr double kPi = 3.14159265358979323846;

using scenario::derive_seed;
using scenario::kActuator;
using scenario::kPlacement;
using scenario::kRadio;
using scenario::kSensor;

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
  read_sensors();
}

int World::alive_count() const {
  return static_cast<int>(std::count_if(robots_.begin(), robots_.end(), [](const Robot& r) { return r.alive; }));
}

std::vector<int> World::due() const {
  std::vector<int> out;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const Robot& r = robots_[i];
    if (!r.alive) continue;
    if (s_.wake_every_step || !r.ever_sent || step_ >= r.hold_until || sensors_changed(r)) out.push_back(static_cast<int>(i));
  }
  return out;
}

bool World::sensors_changed(const Robot& r) const {
  const std::uint8_t m = r.wake_mask;
  return ((m & 1) && r.ir.front_left != r.sent_ir.front_left) ||
         ((m & 2) && r.ir.front_right != r.sent_ir.front_right) ||
         ((m & 4) && r.ir.back != r.sent_ir.back) || ((m & 8) && r.lit != r.sent_lit);
}

bool World::needs_frame(int i, std::int64_t heartbeat, bool defer, std::int64_t margin) const {
  const Robot& r = robots_[static_cast<std::size_t>(i)];
  if (!r.alive) return false;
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
  r.command = c;
  r.hold_until = c.hold_until;
  r.wake_mask = c.wake_mask;
  if (c.broadcast) {
    const SpatialGrid& grid = comm_grid();
    const auto receivers = radio_receivers(grid, comm_points_, comm_alive_, c.robot, s_.comm_range,
                                           s_.noise.message_loss, radio_rng_);
    for (int j : receivers) robots_[static_cast<std::size_t>(j)].pending.push_back(Delivery{step_, *c.broadcast});
    reached = receivers;
  }
  r.command.broadcast.reset();
  return reached;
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
  events_.push_back(Event{step_, "robot_lost", i, why});
}

void World::revive(int i, const std::string& why) {
  Robot& r = robots_[static_cast<std::size_t>(i)];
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
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Robot& r = robots_[i];
    double v = (r.command.left + r.command.right) / 2.0;
    double w = (r.command.right - r.command.left) / wheelbase;
    if (!r.alive) v = w = 0.0;
    if (p > 0.0 && r.alive) {
      // Relative error on the distance and on the angle travelled (SPEC.md 2.3).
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
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Robot& r = robots_[i];
    if (!r.alive) continue;
    r.ir = sense_ir(static_cast<int>(i), poses_, grid, s_.ir_range, s_.body_radius, s_.obstacles);
    if (s_.noise.ir > 0.0) {
      std::uniform_real_distribution<double> u(0.0, 1.0);
      if (u(r.sensor_rng) < s_.noise.ir) r.ir.front_left = !r.ir.front_left;
      if (u(r.sensor_rng) < s_.noise.ir) r.ir.front_right = !r.ir.front_right;
      if (u(r.sensor_rng) < s_.noise.ir) r.ir.back = !r.ir.back;
    }
    if (s_.beacon.enabled) {
      r.lit = sense_light(static_cast<int>(i), poses_, s_.body_radius, beacon, s_.obstacles);
      if (s_.noise.light > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(r.sensor_rng) < s_.noise.light) {
        r.lit = !r.lit;
      }
    }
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
  }
  return out;
}

std::vector<Event> World::drain_events() {
  std::vector<Event> out;
  out.swap(events_);
  return out;
}

}  // namespace swarm::world
