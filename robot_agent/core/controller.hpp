// The robot's controller (robot_agent/README.md "Two layers", "The algorithms"): a pure function of its observation
// and its memory. It knows no DDS, no clock and no position; the same code runs
// in the agent process and in unit tests.
//
// Time contract: the controller is called with the step number of each
// observation. Its output holds unchanged until `Decision::hold_until` unless a
// sensor named in `wake_mask` changes. Waking it at every step, or only at
// those events, gives exactly the same behaviour: every internal transition is
// scheduled at a step the controller announces in advance.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <vector>

#include "common/wire_codes.hpp"
#include "robot_agent/core/evolution.hpp"
#include "robot_agent/core/traits.hpp"
#include "scenario/scenario.hpp"

namespace swarm::agent {

/// What the wheels do; the values are the wire's (MotionCommand.motion).
enum class MotionKind : std::uint8_t {
  kForward = wire::kMotionForward,
  kTurn = wire::kMotionTurn,
  kReverse = wire::kMotionReverse,
  kStop = wire::kMotionStop,
};

/// What the robot is doing, for the record.
enum class State : std::uint8_t {
  kForward = 0,  ///< communication layer: going straight
  kBack = 1,     ///< communication layer: U-turn
  kRandom = 2,   ///< communication layer: turning to a random heading
  kSpin = 3,     ///< avoidance: spinning away from a one-sided reading
  kReverse = 4,  ///< avoidance: backing off (both front sensors)
  kEscape = 5,   ///< avoidance: spinning to a random heading after reversing
  kStop = 6,     ///< avoidance: all three sensors on
};
const char* to_string(State s);

/// Broadcast flags: bit 0, the sender is red (taxis, axis, evolution).
inline constexpr std::uint32_t kFlagRed = 1u << 0;

/// One radio message as heard (the sender's id, its round, flags, the
/// neighbour list of its last completed round and, with evolution, its
/// transcription-factor concentrations).
struct Message {
  int sender = -1;
  int round = 0;
  std::uint32_t flags = 0;
  std::vector<int> neighbours;
  std::vector<float> tfs;
  /// The step it was broadcast at, as the world stamps each delivery (-1: not
  /// known, then the step of the observation that brought it). Not on the wire
  /// of a broadcast; readings.timeout_steps times neighbours by it, so that a
  /// message counts from when it was sent however late the world hands it over.
  std::int64_t sent_step = -1;
  bool operator==(const Message&) const = default;
};

struct Observation {
  std::int64_t step = 0;
  bool ir_left = false;   ///< front-left sensor
  bool ir_right = false;  ///< front-right sensor
  bool ir_back = false;
  bool lit = false;       ///< light sensor
  std::vector<Message> heard;  ///< messages received since the previous call, in arrival order
};

/// Wheel speeds in units per step (differential drive, wheelbase 2 x body radius).
struct Wheels {
  double left = 0.0;
  double right = 0.0;
  MotionKind kind = MotionKind::kStop;
  bool operator==(const Wheels&) const = default;
};

/// Decision::wake_mask bits (the wire's, MotionCommand.wake_mask).
inline constexpr std::uint8_t kWakeIrLeft = wire::kWakeIrLeft;
inline constexpr std::uint8_t kWakeIrRight = wire::kWakeIrRight;
inline constexpr std::uint8_t kWakeIrBack = wire::kWakeIrBack;
inline constexpr std::uint8_t kWakeLight = wire::kWakeLight;

struct Decision {
  Wheels wheels;
  std::int64_t hold_until = 0;  ///< the next step at which the controller must be called (> step)
  std::uint8_t wake_mask = 0;   ///< sensors whose change must wake the controller earlier
  std::optional<Message> broadcast;
};

struct Status {
  State state = State::kForward;
  int degree = 0;  ///< neighbours heard in the last completed round
  bool red = false;
  int group = 0;   ///< concentric: index into group_betas; radial: id mod 3; else 0
  bool insider = false;   ///< localisation: degree >= every neighbour's (last round)
  bool outsider = false;  ///< localisation: degree <= every neighbour's
  double beta = 0.0;      ///< the beta in force (radial: toward its own group; basic, alpha: 0)
};

/// Parameters of one robot's controller, taken from the scenario. A default
/// ControllerParams is `from(Scenario{})`: its defaults are the scenario's.
struct ControllerParams {
  scenario::Algorithm algorithm = scenario::defaults().algorithm;
  int alpha = scenario::defaults().alpha;
  int beta = scenario::defaults().beta;
  int cadence = scenario::defaults().cadence;
  double speed = scenario::defaults().speed;                    ///< units per step
  double turn_rate_rad = scenario::defaults().turn_rate_rad();  ///< radians per step
  int reverse_steps = scenario::defaults().reverse_steps;
  double wheelbase = 2.0 * scenario::defaults().body_radius;   ///< units (2 x body radius)
  scenario::ClockPerturbation clock = scenario::defaults().clock;
  std::vector<int> group_betas = scenario::defaults().group_betas;          ///< concentric
  scenario::BetaMatrix beta_matrix = scenario::defaults().beta_matrix;      ///< radial
  double speed_ratio = scenario::defaults().speed_ratio;                    ///< axis
  scenario::Evolution evolution = scenario::defaults().evolution;
  scenario::Readings readings = scenario::defaults().readings;

  /// Validates `s` (scenario::validate, throws ScenarioError) and takes its values.
  static ControllerParams from(const scenario::Scenario& s);
};

/// The robot's group: concentric, an index into group_betas (3 values: id mod 3;
/// 2 values: 0 when id mod 3 = 0, else 1; 1 value: 0); radial, id mod 3; else 0.
int group_of(const ControllerParams& p, int id);

/// True for the algorithms whose robots turn red and put it in their flags.
bool uses_red(scenario::Algorithm a);

/// The decision of the communication layer at the end of a round (pure; exposed for tests).
enum class Reaction { kNone, kBack, kRandom };

/// What the rule needs beyond the two lists (algorithms after beta).
struct RoundContext {
  int self = 0;                 ///< the robot's id (its group, concentric and radial)
  std::set<int> red;            ///< previous-round neighbours whose last message said red
  std::optional<double> beta;   ///< evolution: the robot's current beta (default: p.beta)
  /// readings.neighbour_map persistent: the last messages of known neighbours not
  /// heard this round; their lists count toward nShared too (null: none).
  const std::map<int, Message>* remembered = nullptr;
  /// readings.random_turn new_id: every id heard before this round (null: none).
  const std::set<int>* ever_heard = nullptr;
  /// readings.random_turn after_back: the robot's last reaction was a BACK.
  bool reconnecting = false;
};

/// Applies the algorithm's rule. `current` is this round's Nlist (sender -> its message),
/// `old_ids` the previous round's neighbour ids, `last_k` the previous degree.
Reaction react(const ControllerParams& p, const std::map<int, Message>& current,
               const std::set<int>& old_ids, int last_k, const RoundContext& ctx = {});

/// The beta threshold applied to a lost robot (robot_agent/README.md "The algorithms": concentric by own
/// group, radial by the matrix [own group][lost robot's group]).
double beta_for(const ControllerParams& p, const RoundContext& ctx, int lost);

/// Localisation labels from this round's messages (a neighbour's degree is the
/// length of its list); nobody heard: neither.
struct Labels {
  bool insider = false;
  bool outsider = false;
};
Labels localise(int own_degree, const std::map<int, Message>& current);

class Controller {
 public:
  Controller(int id, ControllerParams params, std::uint64_t seed);

  /// One call per observation; steps must not decrease.
  Decision step(const Observation& obs);

  Status status() const;
  int id() const { return id_; }
  /// evolution: the TF concentrations (on the simplex); empty otherwise.
  const std::vector<double>& tfs() const { return tf_; }
  /// evolution: the speed factor, beta and red of the phenotype.
  const evo::Phenotype& phenotype() const { return phenotype_; }

 private:
  enum class Sequence { kNone, kReverse, kEscape };
  /// What the avoidance layer does at one step (state kForward: it lets go).
  struct Avoidance {
    State state = State::kForward;
    MotionKind kind = MotionKind::kForward;
    int dir = 1;
    bool active() const { return state != State::kForward; }
  };

  // The four sections of step(), in order.
  Avoidance avoid(const Observation& obs, std::int64_t now);
  void pace_manoeuvre(std::int64_t now, bool avoiding);
  void end_round(std::int64_t now, bool avoiding, Decision& d);
  void output(std::int64_t now, const Avoidance& a, Decision& d) const;

  // Pieces of end_round.
  Message round_message();
  std::set<int> lost_window() const;
  std::map<int, Message> timed_list(std::int64_t now);
  void remember_listed();
  void decide(std::int64_t now, Reaction r, bool avoiding);
  void remember_round();
  void evolve();
  std::int64_t next_round_length();

  void start_turn(std::int64_t now, double angle_rad);
  int steps_for(double angle_rad) const;
  Wheels wheels_for(MotionKind kind, int dir) const;
  double forward_speed() const;
  double own_beta() const;

  int id_;
  ControllerParams p_;
  const AlgorithmTraits* traits_;
  std::mt19937_64 rng_;
  bool started_ = false;
  std::int64_t last_step_ = 0;

  // Round bookkeeping.
  std::int64_t next_round_end_ = 0;
  int round_ = 0;
  std::map<int, Message> nlist_;  // this round's messages, by sender
  // Known neighbours -> consecutive rounds unheard (< readings.lost_after_rounds;
  // with 1, exactly the previous round's senders: OldList).
  std::map<int, int> known_;
  std::map<int, Message> last_msg_;  // known neighbours' latest messages (readings.neighbour_map)
  std::set<int> ever_heard_;         // every id heard in an earlier round (readings.random_turn new_id)
  bool reconnecting_ = false;        // the last reaction was a BACK (readings.random_turn after_back)
  // readings.timeout_steps > 0: each neighbour's latest message and the step it arrived,
  // and the neighbours listed at the previous round's end.
  std::map<int, std::pair<std::int64_t, Message>> heard_at_;
  std::set<int> listed_;
  std::set<int> old_red_;  // known neighbours whose last message said red
  int k_ = 0;
  int last_k_ = 0;

  // Algorithm state.
  int group_ = 0;
  bool red_ = false;
  bool insider_ = false;
  bool outsider_ = false;
  std::vector<evo::Gene> genes_;
  std::vector<double> tf_;
  evo::Phenotype phenotype_;

  // Communication-layer manoeuvre (BACK or RANDOM): a turn of `turn_left_` steps
  // counted from `turn_mark_` while running; paused while avoidance acts.
  State comm_state_ = State::kForward;
  int turn_dir_ = 1;
  std::int64_t turn_left_ = 0;
  std::int64_t turn_mark_ = 0;
  bool turn_running_ = false;

  // Avoidance layer.
  Sequence seq_ = Sequence::kNone;
  std::int64_t seq_end_ = 0;
  int seq_dir_ = 1;
  State avoid_state_ = State::kForward;  // kForward: inactive
};

}  // namespace swarm::agent
