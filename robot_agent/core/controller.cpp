#include "robot_agent/core/controller.hpp"

#include <algorithm>
#include <cmath>

#include "common/assert.hpp"
#include "common/numbers.hpp"

namespace swarm::agent {

using Traits = AlgorithmTraits;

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
  scenario::validate(s);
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
  p.readings = s.readings;
  return p;
}

namespace {
int mod3(int id) { return ((id % 3) + 3) % 3; }
}  // namespace

int group_of(const ControllerParams& p, int id) {
  switch (traits(p.algorithm).group) {
    case Traits::Group::kConcentric: {
      const int g3 = mod3(id);
      if (p.group_betas.size() >= 3) return g3;
      if (p.group_betas.size() == 2) return g3 == 0 ? 0 : 1;
      return 0;
    }
    case Traits::Group::kIdMod3: return mod3(id);
    case Traits::Group::kNone: return 0;
  }
  return 0;
}

bool uses_red(scenario::Algorithm a) { return traits(a).red != Traits::Red::kNever; }

double beta_for(const ControllerParams& p, const RoundContext& ctx, int lost) {
  switch (traits(p.algorithm).beta) {
    case Traits::Beta::kGroup: {
      if (p.group_betas.empty()) return p.beta;
      const auto g = static_cast<std::size_t>(group_of(p, ctx.self));
      SWARM_ASSERT(g < p.group_betas.size());
      return p.group_betas[g];
    }
    case Traits::Beta::kMatrix: {
      const auto own = static_cast<std::size_t>(mod3(ctx.self));
      const auto theirs = static_cast<std::size_t>(mod3(lost));
      SWARM_ASSERT(own < 3 && theirs < 3);
      return p.beta_matrix[own][theirs];
    }
    case Traits::Beta::kPhenotype: return ctx.beta.value_or(p.beta);
    case Traits::Beta::kNone:
    case Traits::Beta::kFixed: return p.beta;
  }
  return p.beta;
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
  const Traits& t = traits(p.algorithm);
  switch (t.rule) {
    case Traits::Rule::kBasic: {
      if (!lost.empty()) return Reaction::kBack;
      for (const auto& [sender, msg] : current) {
        if (!old_ids.count(sender)) return Reaction::kRandom;
      }
      return Reaction::kNone;
    }
    case Traits::Rule::kAlpha:
      if (k < last_k && k < p.alpha) return Reaction::kBack;
      if (k > last_k) return Reaction::kRandom;
      return Reaction::kNone;
    case Traits::Rule::kBeta: {
      const bool red_rule = t.red != Traits::Red::kNever;
      const scenario::Readings& rd = p.readings;
      const bool remaining_only = rd.shared_among == scenario::SharedAmong::kRemaining;
      auto lists = [&](int b, const std::map<int, Message>& from) {
        int n = 0;
        for (const auto& [sender, msg] : from) {
          if (sender == b || (remaining_only && !old_ids.count(sender))) continue;
          if (std::find(msg.neighbours.begin(), msg.neighbours.end(), b) != msg.neighbours.end()) ++n;
        }
        return n;
      };
      for (int b : lost) {
        // Taxis (fig. 5.4): losing a red neighbour always triggers BACK.
        if (red_rule && ctx.red.count(b)) return Reaction::kBack;
        int shared = lists(b, current);
        if (rd.neighbour_map == scenario::NeighbourMap::kPersistent && ctx.remembered != nullptr) {
          shared += lists(b, *ctx.remembered);
        }
        if (rd.beta_count == scenario::BetaCount::kSharedPlusOne) ++shared;  // the lost robot counted
        if (shared <= beta_for(p, ctx, b)) return Reaction::kBack;
      }
      switch (rd.random_turn) {
        case scenario::RandomTurn::kDegreeRise:
          if (k > last_k) return Reaction::kRandom;
          break;
        case scenario::RandomTurn::kNewId:
          for (const auto& [sender, msg] : current) {
            if (ctx.ever_heard == nullptr || !ctx.ever_heard->count(sender)) return Reaction::kRandom;
          }
          break;
        case scenario::RandomTurn::kReappearingId:
          for (const auto& [sender, msg] : current) {
            if (!old_ids.count(sender)) return Reaction::kRandom;
          }
          break;
        case scenario::RandomTurn::kAfterBack:
          if (k > last_k && ctx.reconnecting) return Reaction::kRandom;
          break;
      }
      return Reaction::kNone;
    }
  }
  return Reaction::kNone;
}

Controller::Controller(int id, ControllerParams params, std::uint64_t seed)
    : id_(id), p_(std::move(params)), traits_(&traits(p_.algorithm)), rng_(seed) {
  SWARM_ASSERT(p_.cadence >= 1);
  SWARM_ASSERT(p_.turn_rate_rad > 0.0);
  SWARM_ASSERT(p_.readings.lost_after_rounds >= 1);
  group_ = group_of(p_, id_);
  if (traits_->evolves) {
    genes_ = evo::parse(p_.evolution.genome, p_.evolution);
    tf_ = evo::uniform(p_.evolution.tf_count);
    phenotype_.speed_factor = std::clamp(1.0, p_.evolution.speed_min, p_.evolution.speed_max);
    phenotype_.beta = std::clamp(static_cast<double>(p_.beta), p_.evolution.beta_min, p_.evolution.beta_max);
    phenotype_.red = false;
  }
}

double Controller::forward_speed() const {
  switch (traits_->speed) {
    case Traits::Speed::kAxis: {
      // Speed ratio s (ch. 6.2.2): s > 0 red robots at 1/s, s < 0 the others at 1/|s|.
      const double s = p_.speed_ratio;
      if (s > 0.0 && red_) return p_.speed / s;
      if (s < 0.0 && !red_) return p_.speed / -s;
      return p_.speed;
    }
    case Traits::Speed::kPhenotype: return p_.speed * phenotype_.speed_factor;
    case Traits::Speed::kNominal: return p_.speed;
  }
  return p_.speed;
}

double Controller::own_beta() const {
  switch (traits_->beta) {
    case Traits::Beta::kNone: return 0.0;
    case Traits::Beta::kPhenotype: return phenotype_.beta;
    case Traits::Beta::kFixed:
    case Traits::Beta::kGroup:
    case Traits::Beta::kMatrix: {
      RoundContext ctx;
      ctx.self = id_;
      return beta_for(p_, ctx, id_);
    }
  }
  return 0.0;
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
  SWARM_ASSERT(dir == 1 || dir == -1);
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
  SWARM_ASSERT(!started_ || now >= last_step_);
  if (!started_) {
    started_ = true;
    // A random phase: the first round ends 1..cadence steps after the start.
    next_round_end_ = now + 1 + std::uniform_int_distribution<int>(0, p_.cadence - 1)(rng_);
  }
  last_step_ = now;
  // Taxis, axis: red while the light sensor sees the beacon (ch. 5.2).
  if (traits_->red == Traits::Red::kLight) red_ = obs.lit;
  for (const auto& m : obs.heard) {
    if (m.sender == id_) continue;
    // The latest message of a sender counts; with a timer, from the step it arrived.
    if (p_.readings.timeout_steps > 0) heard_at_[m.sender] = {m.sent_step >= 0 ? m.sent_step : now, m};
    else nlist_[m.sender] = m;
  }
  Decision d;
  const Avoidance a = avoid(obs, now);
  pace_manoeuvre(now, a.active());
  if (now >= next_round_end_) end_round(now, a.active(), d);
  output(now, a, d);
  return d;
}

// --- Avoidance layer: decides whether it holds the motors at this step.
Controller::Avoidance Controller::avoid(const Observation& obs, std::int64_t now) {
  Avoidance a;
  if (obs.ir_left && obs.ir_right && obs.ir_back) {
    seq_ = Sequence::kNone;
    a.state = State::kStop;
    a.kind = MotionKind::kStop;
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
      a.state = State::kReverse;
      a.kind = MotionKind::kReverse;
    } else if (seq_ == Sequence::kEscape) {
      a.state = State::kEscape;
      a.kind = MotionKind::kTurn;
      a.dir = seq_dir_;
    } else if (obs.ir_left != obs.ir_right) {
      // Braitenberg: one step away from the side that sees something, per reading.
      a.state = State::kSpin;
      a.kind = MotionKind::kTurn;
      a.dir = obs.ir_left ? -1 : 1;
    }
  }
  SWARM_ASSERT(seq_ == Sequence::kNone || seq_end_ > now);
  avoid_state_ = a.state;
  return a;
}

// --- A communication-layer manoeuvre pauses while avoidance acts, and resumes after.
void Controller::pace_manoeuvre(std::int64_t now, bool avoiding) {
  if (comm_state_ == State::kForward) return;
  SWARM_ASSERT(comm_state_ == State::kBack || comm_state_ == State::kRandom);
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
void Controller::end_round(std::int64_t now, bool avoiding, Decision& d) {
  const bool timed = p_.readings.timeout_steps > 0;
  if (timed) nlist_ = timed_list(now);
  d.broadcast = round_message();
  RoundContext ctx;
  ctx.self = id_;
  ctx.red = old_red_;
  if (traits_->beta == Traits::Beta::kPhenotype) ctx.beta = phenotype_.beta;
  std::map<int, Message> remembered;
  if (!timed && p_.readings.neighbour_map == scenario::NeighbourMap::kPersistent) {
    for (const auto& [id, msg] : last_msg_) {
      if (!nlist_.count(id)) remembered.emplace(id, msg);
    }
    ctx.remembered = &remembered;
  }
  ctx.ever_heard = &ever_heard_;
  ctx.reconnecting = reconnecting_;
  const Reaction r = react(p_, nlist_, timed ? listed_ : lost_window(), k_, ctx);
  if (r != Reaction::kNone) reconnecting_ = r == Reaction::kBack;
  last_k_ = k_;
  k_ = static_cast<int>(nlist_.size());
  if (traits_->localises) {
    const Labels l = localise(k_, nlist_);
    insider_ = l.insider;
    outsider_ = l.outsider;
  }
  decide(now, r, avoiding);
  if (timed) remember_listed();
  else remember_round();
  if (traits_->evolves) evolve();
  nlist_.clear();
  next_round_end_ = now + next_round_length();
}

Message Controller::round_message() {
  Message b;
  b.sender = id_;
  b.round = round_++;
  b.flags = red_ ? kFlagRed : 0u;
  for (const auto& [sender, msg] : nlist_) b.neighbours.push_back(sender);
  if (traits_->evolves) b.tfs.assign(tf_.begin(), tf_.end());
  return b;
}

// The OldList handed to react(): the known neighbours heard this round, plus
// those unheard for lost_after_rounds rounds with this one (the lost ones).
// With lost_after_rounds = 1 it is exactly the previous round's senders.
std::set<int> Controller::lost_window() const {
  std::set<int> old;
  for (const auto& [id, missed] : known_) {
    if (nlist_.count(id) || missed + 1 >= p_.readings.lost_after_rounds) old.insert(id);
  }
  return old;
}

// The round's reaction becomes a manoeuvre only in FORWARD; while avoidance
// holds the motors it is dropped, or kept paused (readings.spin_discards_decision).
void Controller::decide(std::int64_t now, Reaction r, bool avoiding) {
  if (comm_state_ != State::kForward) return;  // refractory: a turn in progress
  if (avoiding && p_.readings.spin_discards_decision) return;
  if (r == Reaction::kBack) {
    comm_state_ = State::kBack;
    double angle = kPi;
    if (p_.readings.back_turn == scenario::BackTurn::kRandom && std::bernoulli_distribution(0.5)(rng_)) angle = -kPi;
    start_turn(now, angle);
  } else if (r == Reaction::kRandom) {
    comm_state_ = State::kRandom;
    start_turn(now, std::uniform_real_distribution<double>(-kPi, kPi)(rng_));
  }
  if (comm_state_ != State::kForward && turn_left_ == 0) comm_state_ = State::kForward;
  if (comm_state_ != State::kForward && avoiding) turn_running_ = false;  // runs when avoidance lets go
}

void Controller::remember_round() {
  for (auto it = known_.begin(); it != known_.end();) {
    if (!nlist_.count(it->first) && ++it->second >= p_.readings.lost_after_rounds) {
      old_red_.erase(it->first);
      last_msg_.erase(it->first);
      it = known_.erase(it);
    } else {
      ++it;
    }
  }
  // Persistent map: last_msg_ holds a list for every known neighbour (erased with
  // it above), so an unheard one still gives its list until it is lost.
  const bool persistent = p_.readings.neighbour_map == scenario::NeighbourMap::kPersistent;
  for (const auto& [sender, msg] : nlist_) {
    known_[sender] = 0;
    if (persistent) last_msg_[sender] = msg;
    ever_heard_.insert(sender);
    if (msg.flags & kFlagRed) old_red_.insert(sender);
    else old_red_.erase(sender);
  }
}

// readings.timeout_steps > 0: the round's list is every neighbour heard within the
// last timeout_steps steps (a sliding timer per neighbour, whatever the round
// lengths); lost = listed at the previous round's end and no longer listed.
std::map<int, Message> Controller::timed_list(std::int64_t now) {
  std::map<int, Message> current;
  for (auto it = heard_at_.begin(); it != heard_at_.end();) {
    if (now - it->second.first > p_.readings.timeout_steps) {
      it = heard_at_.erase(it);
    } else {
      current.emplace(it->first, it->second.second);
      ++it;
    }
  }
  return current;
}

void Controller::remember_listed() {
  listed_.clear();
  old_red_.clear();
  for (const auto& [sender, msg] : nlist_) {
    listed_.insert(sender);
    ever_heard_.insert(sender);
    if (msg.flags & kFlagRed) old_red_.insert(sender);
  }
}

// Diffusion through this round's broadcasts, expression, phenotype (ch. 6.3.1).
void Controller::evolve() {
  std::vector<evo::Heard> heard;
  heard.reserve(nlist_.size());
  for (const auto& [sender, msg] : nlist_) heard.push_back({&msg.tfs, static_cast<int>(msg.neighbours.size())});
  evo::diffuse(tf_, k_, heard, p_.evolution);
  evo::express(tf_, genes_, p_.evolution);
  evo::apply_phenotype(phenotype_, tf_, p_.evolution);
  red_ = phenotype_.red;
}

std::int64_t Controller::next_round_length() {
  int length = p_.cadence;
  if (p_.clock.max_steps > 0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p_.clock.probability) {
    length += std::uniform_int_distribution<int>(-p_.clock.max_steps, p_.clock.max_steps)(rng_);
  }
  return std::max(1, length);
}

// --- Output and the next step at which something changes by itself.
void Controller::output(std::int64_t now, const Avoidance& a, Decision& d) const {
  std::int64_t hold = next_round_end_;
  if (a.state == State::kSpin && p_.readings.spin == scenario::Spin::kArc) {
    // readings.spin arc: the turn rate kept while going forward (the inner wheel slowed).
    const double v = forward_speed();
    const double w = p_.turn_rate_rad * p_.wheelbase / 2.0;
    d.wheels = {v - a.dir * w, v + a.dir * w, MotionKind::kTurn};
  } else if (a.active()) {
    d.wheels = wheels_for(a.kind, a.dir);
    if (seq_ != Sequence::kNone) hold = std::min(hold, seq_end_);
  } else if (comm_state_ != State::kForward) {
    d.wheels = wheels_for(MotionKind::kTurn, turn_dir_);
    hold = std::min(hold, turn_mark_ + turn_left_);
  } else {
    d.wheels = wheels_for(MotionKind::kForward, 1);
  }
  d.hold_until = std::max(hold, now + 1);
  d.wake_mask = wire::kWakeIr;
  // Red follows the light sensor: its changes alter the status, the flags and (axis) the speed.
  if (traits_->red == Traits::Red::kLight) d.wake_mask |= kWakeLight;
  SWARM_ASSERT(d.hold_until > now);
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
