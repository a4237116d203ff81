// An example robot program written with the SDK (robot_agent/sdk): a robot that
// keeps a target number of neighbours, a behaviour the thesis does not have.
//
// Every `cadence` steps (a round, with a random phase) it broadcasts the ids it
// heard during the round and counts them: k. When k drops below the target
// (k < target and fewer than last round) it turns back (a U-turn, as the
// beta-algorithm's BACK); with k at or above the target it wanders: with
// probability `wander` per round it turns to a random heading. Meanwhile a
// front IR sensor that sees something makes it spin away until it sees nothing
// (left sensor: clockwise; right or both: counter-clockwise).
//
//   agent_command: [neighbour_keeper, --k, 4, --wander, 0.2]
//
// Options: --k N (default 3; 0 .. robots - 1), --wander P (default 0.1; 0 .. 1).
// poses.csv shows its count as `degree` and its target as `beta`.
#pragma once

#include <algorithm>
#include <cstdint>
#include <numbers>
#include <random>
#include <set>

#include "robot_agent/sdk/swarm_sdk.hpp"

namespace swarm::examples {

class NeighbourKeeper {
 public:
  explicit NeighbourKeeper(const sdk::Context& ctx)
      : ctx_(ctx),
        target_(ctx.integer("k", 3)),
        wander_(ctx.number("wander", 0.1)),
        rng_(ctx.seed()) {
    if (target_ < 0 || target_ >= ctx.robots()) {
      throw sdk::BadArgument("--k: value '" + std::to_string(target_) + "': out of range [0, " +
                             std::to_string(ctx.robots() - 1) + "]");
    }
    if (wander_ < 0.0 || wander_ > 1.0) {
      throw sdk::BadArgument("--wander: value '" + std::to_string(wander_) + "': out of range [0, 1]");
    }
  }

  sdk::Decision step(const sdk::Observation& obs) {
    const std::int64_t now = obs.step;
    if (round_end_ < 0) round_end_ = now + 1 + std::uniform_int_distribution<int>(0, ctx_.cadence() - 1)(rng_);
    for (const auto& m : obs.heard) {
      if (m.sender != ctx_.id()) heard_.insert(m.sender);
    }
    sdk::Decision d;
    if (turn_state_ != sdk::State::kForward && now >= turn_end_) turn_state_ = sdk::State::kForward;
    const bool avoiding = obs.ir_left || obs.ir_right;

    if (now >= round_end_) {
      sdk::Message b;
      b.sender = ctx_.id();
      b.round = round_++;
      b.neighbours.assign(heard_.begin(), heard_.end());
      d.broadcast = std::move(b);
      last_k_ = k_;
      k_ = static_cast<int>(heard_.size());
      heard_.clear();
      if (!avoiding && turn_state_ == sdk::State::kForward) {
        if (k_ < target_ && k_ < last_k_) {
          start_turn(now, sdk::State::kBack, std::numbers::pi);  // too few and losing: back to where they were
        } else if (k_ >= target_ && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < wander_) {
          start_turn(now, sdk::State::kRandom, std::uniform_real_distribution<double>(-std::numbers::pi, std::numbers::pi)(rng_));
        }
      }
      round_end_ = now + ctx_.cadence();
    }

    std::int64_t hold = round_end_;
    if (avoiding) {
      turn_state_ = sdk::State::kForward;  // an obstacle ends any manoeuvre
      spinning_ = true;
      d.wheels = ctx_.turn(obs.ir_left && !obs.ir_right ? -1 : 1);
    } else if (turn_state_ != sdk::State::kForward) {
      spinning_ = false;
      d.wheels = ctx_.turn(turn_dir_);
      hold = std::min(hold, turn_end_);
    } else {
      spinning_ = false;
      d.wheels = ctx_.forward();
    }
    d.hold_until = std::max(hold, now + 1);
    d.wake_mask = sdk::kWakeIrLeft | sdk::kWakeIrRight;  // an IR change ends or starts a spin
    return d;
  }

  /// For the record (poses.csv): spin, back, random or forward; the count of
  /// the last completed round as `degree`; the target as `beta` (its threshold).
  sdk::Status status() const {
    sdk::Status s;
    s.state = spinning_ ? sdk::State::kSpin : turn_state_;
    s.degree = k_;
    s.beta = static_cast<double>(target_);
    return s;
  }

  long long target() const { return target_; }

 private:
  void start_turn(std::int64_t now, sdk::State why, double angle_rad) {
    const std::int64_t steps = ctx_.turn_steps(angle_rad);
    if (steps == 0) return;
    turn_state_ = why;
    turn_dir_ = angle_rad >= 0 ? 1 : -1;
    turn_end_ = now + steps;
  }

  const sdk::Context& ctx_;
  long long target_;
  double wander_;
  std::mt19937_64 rng_;
  std::int64_t round_end_ = -1;
  int round_ = 0;
  std::set<int> heard_;
  int k_ = 0;
  int last_k_ = 0;
  sdk::State turn_state_ = sdk::State::kForward;
  int turn_dir_ = 1;
  std::int64_t turn_end_ = 0;
  bool spinning_ = false;
};

}  // namespace swarm::examples
