// The table of scenario keys (README "Running a swarm", scenario files): one
// row per key, the only place a key's name is written in C++. A row gives the
// key's name, type, default, bounds, choice names, its place in a Scenario
// (the member, for a list also the codec that reads, writes and checks it),
// doc, and for a key that can follow another or has an older name, those.
// The rows drive the Scenario's defaults (its constructor), the known-key
// check, the reader, the writer, validate() and to_string() of the choice
// enums (key_access.cpp, scenario.cpp), `swarm keys` (the description the
// tools outside C++ read), the sweep's runs table and the record's scenario
// table; deploy/scenarios/default.yaml is checked against it by keys_test.
//
// Adding a key: a row here, a member (without a default) in scenario.hpp,
// and the code that uses it.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace swarm::scenario {

enum class KeyType {
  kInt,     ///< an integer in [lo, hi]
  kReal,    ///< a finite number in [lo, hi]
  kBool,    ///< true or false (def 0 / 1)
  kChoice,  ///< one of `choices` ("a|b|c", in the order of the C++ enum; def is the index)
  kList,    ///< a list or a structured value, read, written and checked by its codec; default in def_text
};

struct KeySpec {
  std::string_view name;  ///< dotted: "noise.level"
  KeyType type;
  double def;             ///< kInt, kReal; kBool 0 / 1; kChoice the index
  double lo;
  double hi;              ///< kList of integers: the bound of each value
  std::string_view choices;
  std::string_view doc;
  std::string_view def_text = {};  ///< kList: the default as YAML
  std::string_view follows = {};   ///< when unset, the value of this other key
  std::string_view alias = {};     ///< an older name still read (never written)
};

namespace keys_detail {
inline constexpr double k2e40 = 1099511627776.0;           // 2^40
inline constexpr double k2e62 = 4611686018427387904.0;     // 2^62
inline constexpr double kMaxBeta = 10000.0;
// A billion steps: hours of a lockstep run at the best rates measured (README "Performance");
// beyond it a typo (--steps 100000000000) rather than a plan.
inline constexpr double kMaxSteps = 1e9;
using T = KeyType;
}  // namespace keys_detail

// The rows: X(name, type, default, lo, hi, choices, member, codec, doc, def_text,
// follows, alias). `member` is the key's place in a Scenario (s.member);
// `codec` is `scalar` for a number, bool or choice, else the list's codec
// (scenario.cpp, namespace codecs). The order is the order of the written
// scenario; keys of one map are contiguous.
#define SWARM_SCENARIO_KEYS(X) \
  X("robots", kInt, 20, 1, 5000, "", robots, scalar, "number of robots", "", "", "") \
  X("steps", kInt, 100000, 1, keys_detail::kMaxSteps, "", steps, scalar, "steps of the run", "", "", "") \
  X("seed", kInt, 1, 0, keys_detail::k2e62, "", seed, scalar, "fixes every random stream of the run", "", "", "") \
  X("mode", kChoice, 0, 0, 0, "lockstep|realtime", mode, scalar, \
    "lockstep (reproducible) or realtime (wall clock)", "", "", "") \
  X("step_ms", kReal, 10, 0.01, 10000, "", step_ms, scalar, \
    "realtime: wall milliseconds per step at time_scale 1", "", "", "") \
  X("time_scale", kReal, 1, 0.001, 1000, "", time_scale, scalar, \
    "realtime: 2 runs twice as fast as the wall clock", "", "", "") \
  X("answer_timeout", kReal, 30, 0.1, 1e6, "", answer_timeout, scalar, \
    "lockstep: wall seconds without an answer before an agent is given up as hung", "", "", "") \
  X("algorithm", kChoice, 2, 0, 0, "basic|alpha|beta|localisation|taxis|concentric|radial|axis|evolution", algorithm, scalar, \
    "the algorithm (robot_agent/README.md)", "", "", "") \
  X("alpha", kInt, 6, 0, 10000, "", alpha, scalar, "alpha: the degree threshold", "", "", "") \
  X("beta", kInt, 2, 0, keys_detail::kMaxBeta, "", beta, scalar, "beta: the shared-neighbour threshold", "", "", "") \
  X("cadence", kInt, 100, 1, 1000000, "", cadence, scalar, "steps between two broadcasts of a robot", "", "", "") \
  X("comm_range", kReal, 40, 1e-3, 1e6, "", comm_range, scalar, \
    "radio range R, centre to centre (> 2 x body_radius)", "", "", "") \
  X("ir_range", kReal, 8, 0, 1e6, "", ir_range, scalar, \
    "avoidance range, centre to centre (>= 2 x body_radius)", "", "", "") \
  X("body_radius", kReal, 2, 1e-3, 1e4, "", body_radius, scalar, "robot body radius", "", "", "") \
  X("speed", kReal, 0.01, 0, 1, "", speed, scalar, "units per step", "", "", "") \
  X("turn_rate", kReal, 1, 1e-3, 90, "", turn_rate_deg, scalar, "degrees per step, on the spot", "", "", "") \
  X("reverse_steps", kInt, 50, 0, 1000000, "", reverse_steps, scalar, "avoidance: steps of reversing", "", "", "") \
  X("coherence_cadences", kInt, 10, 1, 1000000, "", coherence_cadences, scalar, \
    "disconnected longer than this many cadences: split", "", "", "") \
  X("sample_interval", kInt, 1000, 1, keys_detail::k2e40, "", sample_interval, scalar, \
    "steps between two rows of metrics.csv", "", "", "") \
  X("check_interval", kInt, 100, 1, keys_detail::k2e40, "", check_interval, scalar, \
    "steps between two connectivity checks", "", "", "") \
  X("pose_interval", kInt, 100, 1, keys_detail::k2e40, "", pose_interval, scalar, \
    "steps between two poses of poses.csv (replays, movies, MCAP); a multiple of check_interval or sample_interval", \
    "", "check_interval", "") \
  X("start_radius", kReal, 0, 0, 1e6, "", start_radius, scalar, \
    "start disc radius; 0 = chosen from the swarm size", "", "", "") \
  X("wake_every_step", kBool, 0, 0, 1, "", wake_every_step, scalar, \
    "lockstep debug: wake every agent at every step", "", "", "") \
  X("record_mcap", kBool, 0, 0, 1, "", record_mcap, scalar, \
    "write RUN_DIR/run.mcap (Foxglove) when the run ends", "", "", "") \
  X("view.pose_interval", kInt, 10, 1, keys_detail::k2e40, "", view_pose_interval, scalar, \
    "steps between two poses on swarm view's stream (only while a viewer listens)", "", "", "") \
  X("noise.level", kReal, 0.02, 0, 1, "", noise.level, scalar, \
    "sets message_loss, light and actuator unless set apart", "", "", "") \
  X("noise.message_loss", kReal, 0.02, 0, 1, "", noise.message_loss, scalar, \
    "loss probability (see readings.message_loss)", "", "noise.level", "") \
  X("noise.ir", kReal, 0, 0, 1, "", noise.ir, scalar, \
    "IR false readings per sensor per step (robot_agent/README.md, noise)", "", "", "") \
  X("noise.light", kReal, 0.02, 0, 1, "", noise.light, scalar, \
    "light sensor false readings per step", "", "noise.level", "") \
  X("noise.actuator", kReal, 0.02, 0, 1, "", noise.actuator, scalar, \
    "relative error on distance and angle travelled", "", "noise.level", "") \
  X("readings.back_turn", kChoice, 0, 0, 0, "ccw|random", readings.back_turn, scalar, \
    "BACK turns by +180 degrees (ccw) or to a side drawn at random", "", "", "") \
  X("readings.spin_discards_decision", kBool, 1, 0, 1, "", readings.spin_discards_decision, scalar, \
    "a round ending while avoidance holds the motors loses its decision (false: kept, run after)", "", "", "") \
  X("readings.clock_perturbation_share", kReal, 0.1, 0, 1, "", clock.probability, scalar, \
    "share of rounds lengthened or shortened", "", "", "clock.probability") \
  X("readings.clock_perturbation_steps", kInt, 10, 0, 1000000, "", clock.max_steps, scalar, \
    "largest change of such a round, in steps (< cadence)", "", "", "clock.max_steps") \
  X("readings.actuator_noise", kChoice, 0, 0, 0, "per_step|per_manoeuvre", readings.actuator_noise, scalar, \
    "a fresh actuator error each step, or one per manoeuvre (a change of wheel speeds)", "", "", "") \
  X("readings.lost_after_rounds", kInt, 1, 1, 1000, "", readings.lost_after_rounds, scalar, \
    "a neighbour is lost after this many rounds unheard", "", "", "") \
  X("readings.message_loss", kChoice, 0, 0, 0, "per_delivery|per_broadcast", readings.message_loss, scalar, \
    "one loss draw per receiver, or one per broadcast (all receivers or none hear it)", "", "", "") \
  X("readings.sensor_noise", kChoice, 0, 0, 0, "per_reading|per_decision|false_positive", readings.sensor_noise, scalar, \
    "IR and light false readings: flips per step, flips at p per cadence, or off-to-on only", "", "", "") \
  X("readings.beta_count", kChoice, 0, 0, 0, "shared|shared_plus_one", readings.beta_count, scalar, \
    "BACK when the neighbours listing the lost robot are <= beta, or that count + 1 <= beta", "", "", "") \
  X("readings.shared_among", kChoice, 0, 0, 0, "current|remaining", readings.shared_among, scalar, \
    "shared neighbours counted over this round's list, or only those also in the last round's", "", "", "") \
  X("readings.neighbour_map", kChoice, 0, 0, 0, "round|persistent", readings.neighbour_map, scalar, \
    "lists counted: this round's messages, or also those of neighbours unheard this round", "", "", "") \
  X("readings.random_turn", kChoice, 0, 0, 0, "degree_rise|new_id|reappearing_id|after_back", readings.random_turn, scalar, \
    "RANDOM when k > lastK, an id never heard before appears, any id not in the last list, or k > lastK after a BACK", "", "", "") \
  X("readings.timeout_steps", kInt, 0, 0, 1000000, "", readings.timeout_steps, scalar, \
    "0: neighbours kept per round; > 0: a neighbour stays listed until unheard for this many steps", "", "", "") \
  X("readings.spin", kChoice, 0, 0, 0, "on_spot|arc", readings.spin, scalar, \
    "avoidance SPIN turns on the spot, or on an arc (the turn rate while going forward)", "", "", "") \
  X("initial_poses", kList, 0, 0, 0, "", initial_poses, poses, \
    "optional [[x, y, theta_degrees], ...], one per robot", "[]", "", "") \
  X("beacon.enabled", kBool, 0, 0, 1, "", beacon.enabled, scalar, "the light beacon is on", "", "", "") \
  X("beacon.x", kReal, 0, -1e9, 1e9, "", beacon.x, scalar, "beacon position", "", "", "") \
  X("beacon.y", kReal, 1000, -1e9, 1e9, "", beacon.y, scalar, "beacon position", "", "", "") \
  X("obstacles", kList, 0, 0, 0, "", obstacles, \
    obstacles, "[{disc: [x, y, r]}, {polygon: [[x, y], ...]}] or thesis_gaps", "[]", "", "") \
  X("faults", kList, 0, 0, 0, "", faults, faults, "the fault timeline (faults.yaml)", "[]", "", "") \
  X("agent_command", kList, 0, 0, 0, "", agent_command, command, \
    "each robot's program and its arguments (robot_agent/README.md)", "robot_agent", "", "") \
  X("group_betas", kList, 0, 0, keys_detail::kMaxBeta, "", group_betas, \
    group_betas, "concentric: beta per group", "[7, 3, 1]", "", "") \
  X("radial_preset", kChoice, 0, 0, 0, "topology_a|topology_b|custom", radial_preset, scalar, \
    "radial: the preference matrix", "", "", "") \
  X("radial_betas", kList, 0, 0, keys_detail::kMaxBeta, "", radial_betas, \
    radial_betas, "radial presets: own, preferred, other group", "[7, 3, 1]", "", "") \
  X("beta_matrix", kList, 0, 0, keys_detail::kMaxBeta, "", beta_matrix, \
    beta_matrix, "radial, custom: [own group][lost robot's group]", "(from radial_preset)", "", "") \
  X("speed_ratio", kReal, 10, -1e6, 1e6, "", speed_ratio, scalar, \
    "axis: > 0 red robots at speed / s; < 0 the others", "", "", "") \
  X("evolution.genome", kList, 0, 0, 100, "", evolution.genome, genome, \
    "integers 0..100, the same in every robot", "[]", "", "") \
  X("evolution.tf_count", kInt, 10, 6, 100, "", evolution.tf_count, scalar, "transcription factors", "", "", "") \
  X("evolution.promoter_threshold", kInt, 10, 0, 101, "", evolution.promoter_threshold, scalar, \
    "a base below this starts a gene", "", "", "") \
  X("evolution.max_genes", kInt, 100, 0, 100000, "", evolution.max_genes, scalar, \
    "upper limit of genes read", "", "", "") \
  X("evolution.expression_rate", kReal, 0.1, 0, 1e3, "", evolution.expression_rate, scalar, \
    "an active gene adds base#10 / 100 x this", "", "", "") \
  X("evolution.decay", kReal, 0.01, 0, 1, "", evolution.decay, scalar, \
    "subtracted from every TF each round", "", "", "") \
  X("evolution.diffusion_threshold", kReal, 0.1, 0, 1, "", evolution.diffusion_threshold, scalar, \
    "TFs above it diffuse", "", "", "") \
  X("evolution.diffusion_fraction", kReal, 0.2, 0, 1, "", evolution.diffusion_fraction, scalar, \
    "fraction given away per round", "", "", "") \
  X("evolution.switch_threshold", kReal, 0.05, 0, 1, "", evolution.switch_threshold, scalar, \
    "pair difference that switches a phenotype", "", "", "") \
  X("evolution.speed_step", kReal, 0.1, 0, 1e3, "", evolution.speed_step, scalar, \
    "speed factor change per round", "", "", "") \
  X("evolution.speed_min", kReal, 0.1, 0, 1e3, "", evolution.speed_min, scalar, \
    "speed factor bounds (x speed)", "", "", "") \
  X("evolution.speed_max", kReal, 1, 0, 1e3, "", evolution.speed_max, scalar, \
    "speed factor bounds (x speed)", "", "", "") \
  X("evolution.beta_step", kReal, 1, 0, 1e4, "", evolution.beta_step, scalar, "beta change per round", "", "", "") \
  X("evolution.beta_min", kReal, 1, 0, 1e4, "", evolution.beta_min, scalar, "beta bounds", "", "", "") \
  X("evolution.beta_max", kReal, 10, 0, 1e4, "", evolution.beta_max, scalar, "beta bounds", "", "", "")

inline constexpr KeySpec kKeys[] = {
#define SWARM_KEY_SPEC(name, type, def, lo, hi, choices, member, codec, doc, def_text, follows, alias) \
  {name, keys_detail::T::type, def, lo, hi, choices, doc, def_text, follows, alias},
    SWARM_SCENARIO_KEYS(SWARM_KEY_SPEC)
#undef SWARM_KEY_SPEC
};

/// The entry of a key; a name not in the table does not compile.
consteval const KeySpec& key_spec(std::string_view name) {
  for (const KeySpec& k : kKeys) {
    if (k.name == name) return k;
  }
  throw "not a scenario key";  // reached only at compile time: a compile error
}

/// The table, at run time.
inline std::span<const KeySpec> keys() { return kKeys; }

/// The entry of a key at run time, or nullptr.
inline const KeySpec* find_key(std::string_view name) {
  for (const KeySpec& k : kKeys) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

}  // namespace swarm::scenario
