#include "world_server/core/faults.hpp"

#include <algorithm>
#include <cmath>

#include "common/numbers.hpp"
#include "scenario/scenario.hpp"

namespace swarm::world {
namespace {

using scenario::Fault;
using scenario::FaultKind;

bool is_radio(FaultKind k) {
  return k == FaultKind::kLoss || k == FaultKind::kPartition || k == FaultKind::kRange || k == FaultKind::kDelay;
}
bool is_sensor(FaultKind k) { return k == FaultKind::kIr || k == FaultKind::kLight; }

std::uint64_t purpose_of(FaultKind k) {
  switch (k) {
    case FaultKind::kRange: return kFaultRangePurpose;
    case FaultKind::kDelay: return kFaultDelayPurpose;
    default: return kFaultLossPurpose;
  }
}

/// Bearing of direction d relative to heading theta, wrapped to (-pi, pi].
double bearing(const Point& d, double theta) {
  double b = std::remainder(std::atan2(d.y(), d.x()) - theta, 2.0 * kPi);
  if (b <= -kPi) b += 2.0 * kPi;
  return b;
}

}  // namespace

const char* to_string(ProcessOrder::Action a) {
  switch (a) {
    case ProcessOrder::Action::kKill: return "kill";
    case ProcessOrder::Action::kStop: return "stop";
    case ProcessOrder::Action::kCont: return "cont";
    case ProcessOrder::Action::kRestart: return "restart";
  }
  return "?";
}

const char* fault_kind_name(FaultKind k) { return scenario::to_string(k); }

bool in_set(const scenario::RobotSet& s, int robot) {
  return s.all || std::find(s.ids.begin(), s.ids.end(), robot) != s.ids.end();
}

FaultEngine::FaultEngine(int robots, std::uint64_t seed, double comm_range)
    : n_(robots),
      seed_(seed),
      comm_range_(comm_range),
      frozen_by_(static_cast<std::size_t>(robots), kNone),
      awaiting_(static_cast<std::size_t>(robots), 0),
      range_of_(static_cast<std::size_t>(robots), -1),
      delay_of_(static_cast<std::size_t>(robots), -1) {}

void FaultEngine::schedule(Fault f, std::int64_t now) {
  Pending p;
  p.at = f.at < 0 ? now : f.at;
  p.seq = next_seq_++;
  p.f = std::move(f);
  const auto pos = std::upper_bound(pending_.begin(), pending_.end(), p, [](const Pending& a, const Pending& b) {
    return a.at != b.at ? a.at < b.at : a.seq < b.seq;
  });
  pending_.insert(pos, std::move(p));
}

bool FaultEngine::has_due(std::int64_t now) const { return !pending_.empty() && pending_.front().at <= now; }

std::pair<Fault, std::uint64_t> FaultEngine::pop_due() {
  Pending p = std::move(pending_.front());
  pending_.erase(pending_.begin());
  return {std::move(p.f), p.seq};
}

FaultEntry& FaultEngine::activate(Fault f, std::uint64_t seq, std::int64_t now, std::span<const Pose> poses,
                                  std::span<const std::uint8_t> alive) {
  FaultEntry e;
  e.seq = seq;
  e.start = now;
  if (f.duration) e.end = now + std::max<std::int64_t>(0, *f.duration);
  e.rng.seed(scenario::derive_seed(seed_, purpose_of(f.kind), seq));
  const auto n = static_cast<std::size_t>(n_);
  if (f.kind == FaultKind::kPartition) {
    e.side.assign(n, 0);
    if (f.split == Fault::Split::kSets) {
      for (std::size_t i = 0; i < n; ++i) {
        int side = static_cast<int>(f.sets.size());
        for (std::size_t k = 0; k < f.sets.size(); ++k) {
          if (std::find(f.sets[k].begin(), f.sets[k].end(), static_cast<int>(i)) != f.sets[k].end()) {
            side = static_cast<int>(k);
            break;
          }
        }
        e.side[i] = side;
      }
    } else {
      Point c{0.0, 0.0};
      if (f.point) {
        c = *f.point;
      } else {
        int count = 0;
        for (std::size_t i = 0; i < n && i < poses.size(); ++i) {
          if (alive[i] == 0) continue;
          c += poses[i].position;
          ++count;
        }
        if (count > 0) c /= static_cast<double>(count);
      }
      const double a = f.angle_deg * kPi / 180.0;
      const Point d{std::cos(a), std::sin(a)};
      for (std::size_t i = 0; i < n && i < poses.size(); ++i) {
        const Point v = poses[i].position - c;
        if (f.split == Fault::Split::kLine) {
          e.side[i] = d.x() * v.y() - d.y() * v.x() >= 0.0 ? 0 : 1;
        } else {
          e.side[i] = v.norm() <= f.radius ? 0 : 1;
        }
      }
    }
  } else if (f.kind == FaultKind::kRange) {
    e.noise.assign(n, 1.0);
    if (f.range_noise > 0.0) {
      std::uniform_real_distribution<double> u(1.0 - f.range_noise, 1.0 + f.range_noise);
      for (std::size_t i = 0; i < n; ++i) {
        if (in_set(f.robots, static_cast<int>(i))) e.noise[i] = u(e.rng);
      }
    }
  }
  if (is_radio(f.kind)) ++radio_entries_;
  if (is_sensor(f.kind)) ++sensor_entries_;
  if (f.kind == FaultKind::kWheel) ++wheel_entries_;
  e.f = std::move(f);
  active_.push_back(std::move(e));
  rebuild();
  return active_.back();
}

int FaultEngine::expired(std::int64_t now) const {
  for (std::size_t k = 0; k < active_.size(); ++k) {
    if (active_[k].end <= now) return static_cast<int>(k);
  }
  return -1;
}

FaultEntry FaultEngine::remove(std::size_t k) {
  FaultEntry e = std::move(active_[k]);
  active_.erase(active_.begin() + static_cast<std::ptrdiff_t>(k));
  if (is_radio(e.f.kind)) --radio_entries_;
  if (is_sensor(e.f.kind)) --sensor_entries_;
  if (e.f.kind == FaultKind::kWheel) --wheel_entries_;
  rebuild();
  return e;
}

void FaultEngine::rebuild() {
  std::fill(range_of_.begin(), range_of_.end(), -1);
  std::fill(delay_of_.begin(), delay_of_.end(), -1);
  for (std::size_t k = 0; k < active_.size(); ++k) {
    const Fault& f = active_[k].f;
    if (f.kind != FaultKind::kRange && f.kind != FaultKind::kDelay) continue;
    auto& cache = f.kind == FaultKind::kRange ? range_of_ : delay_of_;
    for (int i = 0; i < n_; ++i) {
      if (in_set(f.robots, i)) cache[static_cast<std::size_t>(i)] = static_cast<int>(k);  // the latest wins
    }
  }
}

void FaultEngine::set_frozen(int i, std::uint64_t by) {
  auto& slot = frozen_by_[static_cast<std::size_t>(i)];
  if (slot == kNone && by != kNone) ++frozen_count_;
  if (slot != kNone && by == kNone) --frozen_count_;
  slot = by;
}

std::vector<int> FaultEngine::awaiting_list() const {
  std::vector<int> out;
  for (int i = 0; i < n_; ++i) {
    if (awaiting_[static_cast<std::size_t>(i)] != 0) out.push_back(i);
  }
  return out;
}

double FaultEngine::reach(int s) const {
  const int k = range_of_[static_cast<std::size_t>(s)];
  if (k < 0) return comm_range_;
  const FaultEntry& e = active_[static_cast<std::size_t>(k)];
  double r = (e.f.range ? *e.f.range : e.f.factor * comm_range_) * e.noise[static_cast<std::size_t>(s)];
  if (e.f.lobes > 0) r *= 1.0 + std::abs(e.f.amplitude);
  return std::max(0.0, r);
}

double FaultEngine::range_towards(int s, int r, std::span<const Pose> poses) const {
  const int k = range_of_[static_cast<std::size_t>(s)];
  if (k < 0) return comm_range_;
  const FaultEntry& e = active_[static_cast<std::size_t>(k)];
  double range = (e.f.range ? *e.f.range : e.f.factor * comm_range_) * e.noise[static_cast<std::size_t>(s)];
  if (e.f.lobes > 0) {
    const Pose& ps = poses[static_cast<std::size_t>(s)];
    const double b = bearing(poses[static_cast<std::size_t>(r)].position - ps.position, ps.theta);
    range *= 1.0 + e.f.amplitude * std::cos(static_cast<double>(e.f.lobes) * b);
  }
  return range;
}

bool FaultEngine::hears(int s, int r, std::span<const Pose> poses) const {
  const double range = range_towards(s, r, poses);
  if (!(range >= 0.0)) return false;
  return (poses[static_cast<std::size_t>(r)].position - poses[static_cast<std::size_t>(s)].position).squaredNorm() <=
         range * range;
}

bool FaultEngine::cut(int s, int r) const {
  for (const FaultEntry& e : active_) {
    if (e.f.kind != FaultKind::kPartition) continue;
    if (e.side[static_cast<std::size_t>(s)] != e.side[static_cast<std::size_t>(r)]) return true;
  }
  return false;
}

bool FaultEngine::lost(int s, int r) {
  bool out = false;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (FaultEntry& e : active_) {
    const Fault& f = e.f;
    if (f.kind != FaultKind::kLoss) continue;
    if (!in_set(f.senders, s) || !in_set(f.receivers, r)) continue;
    if (!f.links.empty()) {
      bool on = false;
      for (const auto& [a, b] : f.links) {
        if ((a == s && b == r) || (!f.directed && a == r && b == s)) {
          on = true;
          break;
        }
      }
      if (!on) continue;
    }
    if (f.bursty) {
      const std::uint64_t key = static_cast<std::uint64_t>(s) * static_cast<std::uint64_t>(n_) + static_cast<std::uint64_t>(r);
      bool& bad = e.bad[key];
      const double flip = u(e.rng);
      bad = bad ? !(flip < f.p_bg) : flip < f.p_gb;
      if (u(e.rng) < (bad ? f.loss_bad : f.loss_good)) out = true;
    } else {
      if (u(e.rng) < f.p) out = true;
    }
  }
  return out;
}

FaultEntry* FaultEngine::delay_for(int r) {
  const int k = delay_of_[static_cast<std::size_t>(r)];
  return k < 0 ? nullptr : &active_[static_cast<std::size_t>(k)];
}

void FaultEngine::sense(int i, IrReading& ir, bool& lit) const {
  for (const FaultEntry& e : active_) {
    if (!in_set(e.f.robots, i)) continue;
    if (e.f.kind == FaultKind::kIr) {
      ir.front_left = ir.front_right = ir.back = e.f.stuck_on;
    } else if (e.f.kind == FaultKind::kLight) {
      lit = false;
    }
  }
}

void FaultEngine::wheel(int i, double& left, double& right) const {
  for (const FaultEntry& e : active_) {
    if (e.f.kind != FaultKind::kWheel || !in_set(e.f.robots, i)) continue;
    (e.f.left_wheel ? left : right) *= e.f.wheel_factor;
  }
}

}  // namespace swarm::world
