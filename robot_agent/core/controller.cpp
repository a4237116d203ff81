#include "robot_agent/core/controller.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::agent {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

const char* to_string(State s) {
  switch (s) {
    case State::kForward: return "forward";
    case State::kBack: return "back";
    case State::kRandom: return "random";
    case State::kSpin: return "spin";
    case State::kReverse: return "reverse";
    case State::kEscape: return "escape";
    case State::kStop: return "stop";
  }
  return "?";
}

ControllerParams ControllerParams::from(const scenario::Scenario& s) {
  ControllerParams p;
  p.algorithm = s.algorithm;
  p.alpha = s.alpha;
  p.beta = s.beta;
  p.cadence = s.cadence;
  p.speed = s.speed;
  p.turn_rate_rad = s.turn_rate_rad();
  p.reverse_steps = s.reverse_steps;
  p.wheelbase = 2.0 * s.body_radius;
  p.clock = s.clock;
  p.group_betas = s.group_betas;
  p.beta_matrix = s.beta_matrix;
  p.speed_ratio = s.speed_ratio;
  p.evolution = s.evolution;
  return p;
}

int group_of(const ControllerParams& p, int id) {
  const int g3 = ((id % 3) + 3) % 3;
  switch (p.algorithm) {
    case scenario::Algorithm::kConcentric:
      if (p.group_betas.size() >= 3) return g3;
      if (p.group_betas.size() == 2) return g3 == 0 ? 0 : 1;
      return 0;
    case scenario::Algorithm::kRadial: return g3;
    default: return 0;
  }
}

bool uses_red(scenario::Algorithm a) {
  return a == scenario::Algorithm::kTaxis || a == scenario::Algorithm::kAxis || a == scenario::Algorithm::kEvolution;
}

double beta_for(const ControllerParams& p, const RoundContext& ctx, int lost) {
  switch (p.algorithm) {
    case scenario::Algorithm::kConcentric:
      if (p.group_betas.empty()) return p.beta;
      return p.group_betas[static_cast<std::size_t>(group_of(p, ctx.self))];
    case scenario::Algorithm::kRadial: {
      const auto own = static_cast<std::size_t>(((ctx.self % 3) + 3) % 3);
      const auto theirs = static_cast<std::size_t>(((lost % 3) + 3) % 3);
      return p.beta_matrix[own][theirs];
    }
    case scenario::Algorithm::kEvolution: return ctx.beta.value_or(p.beta);
    default: return p.beta;
  }
}

Labels localise(int own_degree, const std::map<int, Message>& current) {
  Labels l;
  if (current.empty()) return l;
  l.insider = l.outsider = true;
  for (const auto& [sender, msg] : current) {
    const int d = static_cast<int>(msg.neighbours.size());
    if (own_degree < d) l.insider = false;
    if (own_degree > d) l.outsider = false;
  }
  return l;
}

Reaction react(const ControllerParams& p, const std::map<int, Message>& current,
               const std::set<int>& old_ids, int last_k, const RoundContext& ctx) {
  const int k = static_cast<int>(current.size());
  std::vector<int> lost;
  for (int b : old_ids) {
    if (!current.count(b)) lost.push_back(b);
  }
  switch (p.algorithm) {
    case scenario::Algorithm::kBasic: {
      if (!lost.empty()) return Reaction::kBack;
      for (const auto& [sender, msg] : current) {
        if (!old_ids.count(sender)) return Reaction::kRandom;
      }
      return Reaction::kNone;
    }
    case scenario::Algorithm::kAlpha:
      if (k < last_k && k < p.alpha) return Reaction::kBack;
      if (k > last_k) return Reaction::kRandom;
      return Reaction::kNone;
    case scenario::Algorithm::kBeta:
    case scenario::Algorithm::kLocalisation:
    case scenario::Algorithm::kTaxis:
    case scenario::Algorithm::kConcentric:
    case scenario::Algorithm::kRadial:
    case scenario::Algorithm::kAxis:
    case scenario::Algorithm::kEvolution: {
      const bool red_rule = uses_red(p.algorithm);
      for (int b : lost) {
        // Taxis (fig. 5.4): losing a red neighbour always triggers BACK.
        if (red_rule && ctx.red.count(b)) return Reaction::kBack;
        int shared = 0;
        for (const auto& [sender, msg] : current) {
          if (std::find(msg.neighbours.begin(), msg.neighbours.end(), b) != msg.neighbours.end()) ++shared;
        }
        if (shared <= beta_for(p, ctx, b)) return Reaction::kBack;
      }
      if (k > last_k) return Reaction::kRandom;
      return Reaction::kNone;
    }
  }
  return Reaction::kNone;
}

Controller::Controller(int id, ControllerParams params, std::uint64_t seed)
    : id_(id), p_(std::move(params)), rng_(seed) {
  group_ = group_of(p_, id_);
  if (p_.algorithm == scenario::Algorithm::kEvolution) {
    genes_ = evo::parse(p_.evolution.genome, p_.evolution);
    tf_ = evo::uniform(p_.evolution.tf_count);
    phenotype_.speed_factor = std::clamp(1.0, p_.evolution.speed_min, p_.evolution.speed_max);
    phenotype_.beta = std::clamp(static_cast<double>(p_.beta), p_.evolution.beta_min, p_.evolution.beta_max);
    phenotype_.red = false;
  }
}

double Controller::forward_speed() const {
  switch (p_.algorithm) {
    case scenario::Algorithm::kAxis: {
      // Speed ratio s (ch. 6.2.2): s > 0 red robots at 1/s, s < 0 the others at 1/|s|.
      const double s = p_.speed_ratio;
      if (s > 0.0 && red_) return p_.speed / s;
      if (s < 0.0 && !red_) return p_.speed / -s;
      return p_.speed;
    }
    case scenario::Algorithm::kEvolution: return p_.speed * phenotype_.speed_factor;
    default: return p_.speed;
  }
}

double Controller::own_beta() const {
  switch (p_.algorithm) {
    case scenario::Algorithm::kBasic:
    case scenario::Algorithm::kAlpha: return 0.0;
    case scenario::Algorithm::kEvolution: return phenotype_.beta;
    default: {
      RoundContext ctx;
      ctx.self = id_;
      return beta_for(p_, ctx, id_);
    }
  }
}

int Controller::steps_for(double angle_rad) const {
  return static_cast<int>(std::lround(std::abs(angle_rad) / p_.turn_rate_rad));
}

void Controller::start_turn(std::int64_t now, double angle_rad) {
  turn_dir_ = angle_rad >= 0 ? 1 : -1;
  turn_left_ = steps_for(angle_rad);
  turn_mark_ = now;
  turn_running_ = true;
}

Wheels Controller::wheels_for(MotionKind kind, int dir) const {
  const double w = p_.turn_rate_rad * p_.wheelbase / 2.0;  // wheel speed for the turn rate
  switch (kind) {
    case MotionKind::kForward: {
      const double v = forward_speed();
      return {v, v, kind};
    }
    case MotionKind::kTurn: return {-dir * w, dir * w, kind};
    case MotionKind::kReverse: return {-p_.speed, -p_.speed, kind};
    case MotionKind::kStop: return {0.0, 0.0, kind};
  }
  return {};
}

Decision Controller::step(const Observation& obs) {
  const std::int64_t now = obs.step;
  if (!started_) {
    started_ = true;
    // A random phase: the first round ends 1..cadence steps after the start.
    next_round_end_ = now + 1 + std::uniform_int_distribution<int>(0, p_.cadence - 1)(rng_);
  }
  last_step_ = now;
  // Taxis, axis: red while the light sensor sees the beacon (ch. 5.2).
  if (p_.algorithm == scenario::Algorithm::kTaxis || p_.algorithm == scenario::Algorithm::kAxis) red_ = obs.lit;
  for (const auto& m : obs.heard) {
    if (m.sender != id_) nlist_[m.sender] = m;  // the latest message of a sender counts
  }

  // --- Avoidance layer: decides whether it holds the motors at this step.
  Decision d;
  const bool all3 = obs.ir_left && obs.ir_right && obs.ir_back;
  MotionKind avoid_kind = MotionKind::kForward;
  int avoid_dir = 1;
  avoid_state_ = State::kForward;
  if (all3) {
    seq_ = Sequence::kNone;
    avoid_state_ = State::kStop;
    avoid_kind = MotionKind::kStop;
  } else {
    if (seq_ == Sequence::kReverse && now >= seq_end_) {
      // Reversing is over: spin to a random heading.
      const double angle = std::uniform_real_distribution<double>(-kPi, kPi)(rng_);
      seq_dir_ = angle >= 0 ? 1 : -1;
      seq_end_ = now + steps_for(angle);
      seq_ = seq_end_ > now ? Sequence::kEscape : Sequence::kNone;
    }
    if (seq_ == Sequence::kEscape && now >= seq_end_) seq_ = Sequence::kNone;
    if (seq_ == Sequence::kNone && obs.ir_left && obs.ir_right) {
      seq_ = Sequence::kReverse;
      seq_end_ = now + std::max(1, p_.reverse_steps);
    }
    if (seq_ == Sequence::kReverse) {
      avoid_state_ = State::kReverse;
      avoid_kind = MotionKind::kReverse;
    } else if (seq_ == Sequence::kEscape) {
      avoid_state_ = State::kEscape;
      avoid_kind = MotionKind::kTurn;
      avoid_dir = seq_dir_;
    } else if (obs.ir_left != obs.ir_right) {
      // Braitenberg: one step away from the side that sees something, per reading.
      avoid_state_ = State::kSpin;
      avoid_kind = MotionKind::kTurn;
      avoid_dir = obs.ir_left ? -1 : 1;
    }
  }
  const bool avoiding = avoid_state_ != State::kForward;

  // --- A communication-layer manoeuvre pauses while avoidance acts, and resumes after.
  if (comm_state_ != State::kForward) {
    if (turn_running_ && avoiding) {
      turn_left_ -= now - turn_mark_;
      turn_running_ = false;
    } else if (!turn_running_ && !avoiding) {
      turn_mark_ = now;
      turn_running_ = true;
    }
    if (turn_running_ && now >= turn_mark_ + turn_left_) comm_state_ = State::kForward;
  }

  // --- The cadence round.
  if (now >= next_round_end_) {
    Message b;
    b.sender = id_;
    b.round = round_++;
    b.flags = red_ ? kFlagRed : 0u;
    for (const auto& [sender, msg] : nlist_) b.neighbours.push_back(sender);
    const bool evolution = p_.algorithm == scenario::Algorithm::kEvolution;
    if (evolution) b.tfs.assign(tf_.begin(), tf_.end());
    d.broadcast = std::move(b);

    RoundContext ctx;
    ctx.self = id_;
    ctx.red = old_red_;
    if (evolution) ctx.beta = phenotype_.beta;
    const Reaction r = react(p_, nlist_, old_ids_, k_, ctx);
    last_k_ = k_;
    k_ = static_cast<int>(nlist_.size());
    if (p_.algorithm == scenario::Algorithm::kLocalisation) {
      const Labels l = localise(k_, nlist_);
      insider_ = l.insider;
      outsider_ = l.outsider;
    }
    if (!avoiding && comm_state_ == State::kForward) {
      if (r == Reaction::kBack) {
        comm_state_ = State::kBack;
        start_turn(now, kPi);
      } else if (r == Reaction::kRandom) {
        comm_state_ = State::kRandom;
        start_turn(now, std::uniform_real_distribution<double>(-kPi, kPi)(rng_));
      }
      if (comm_state_ != State::kForward && turn_left_ == 0) comm_state_ = State::kForward;
    }
    old_ids_.clear();
    old_red_.clear();
    for (const auto& [sender, msg] : nlist_) {
      old_ids_.insert(sender);
      if (msg.flags & kFlagRed) old_red_.insert(sender);
    }
    if (evolution) {
      // Diffusion through this round's broadcasts, expression, phenotype (ch. 6.3.1).
      std::vector<evo::Heard> heard;
      heard.reserve(nlist_.size());
      for (const auto& [sender, msg] : nlist_) heard.push_back({&msg.tfs, static_cast<int>(msg.neighbours.size())});
      evo::diffuse(tf_, k_, heard, p_.evolution);
      evo::express(tf_, genes_, p_.evolution);
      evo::apply_phenotype(phenotype_, tf_, p_.evolution);
      red_ = phenotype_.red;
    }
    nlist_.clear();

    int length = p_.cadence;
    if (p_.clock.max_steps > 0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p_.clock.probability) {
      length += std::uniform_int_distribution<int>(-p_.clock.max_steps, p_.clock.max_steps)(rng_);
    }
    next_round_end_ = now + std::max(1, length);
  }

  // --- Output and the next step at which something changes by itself.
  std::int64_t hold = next_round_end_;
  if (avoiding) {
    d.wheels = wheels_for(avoid_kind, avoid_dir);
    if (seq_ != Sequence::kNone) hold = std::min(hold, seq_end_);
  } else if (comm_state_ != State::kForward) {
    d.wheels = wheels_for(MotionKind::kTurn, turn_dir_);
    hold = std::min(hold, turn_mark_ + turn_left_);
  } else {
    d.wheels = wheels_for(MotionKind::kForward, 1);
  }
  d.hold_until = std::max(hold, now + 1);
  d.wake_mask = kWakeIrLeft | kWakeIrRight | kWakeIrBack;
  // Red follows the light sensor: its changes alter the status, the flags and (axis) the speed.
  if (p_.algorithm == scenario::Algorithm::kTaxis || p_.algorithm == scenario::Algorithm::kAxis) d.wake_mask |= kWakeLight;
  return d;
}

Status Controller::status() const {
  Status s;
  s.state = avoid_state_ != State::kForward ? avoid_state_ : comm_state_;
  s.degree = k_;
  s.red = red_;
  s.group = group_;
  s.insider = insider_;
  s.outsider = outsider_;
  s.beta = own_beta();
  return s;
}

}  // namespace swarm::agent
