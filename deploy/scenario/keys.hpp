// The table of scenario keys: name, type, default, bounds and doc of every key
// (README "Running a swarm", scenario files). It drives the Scenario struct's defaults (at compile
// time, key_default), the known-key check, the reader, the writer and
// validate() (scenario.cpp), and deploy/scenarios/default.yaml is checked
// against it by scenario_test.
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
  kList,    ///< a list or a structured value, read and written by its own code; default in def_text
};

struct KeySpec {
  std::string_view name;  ///< dotted: "noise.level"
  KeyType type;
  double def;             ///< kInt, kReal; kBool 0 / 1; kChoice the index
  double lo;
  double hi;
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

// The order is the order of the written scenario; keys of one map are contiguous.
inline constexpr KeySpec kKeys[] = {
#define SWARM_K keys_detail
    {"robots", SWARM_K::T::kInt, 20, 1, 5000, "", "number of robots"},
    {"steps", SWARM_K::T::kInt, 100000, 1, SWARM_K::kMaxSteps, "", "steps of the run"},
    {"seed", SWARM_K::T::kInt, 1, 0, SWARM_K::k2e62, "", "fixes every random stream of the run"},
    {"mode", SWARM_K::T::kChoice, 0, 0, 0, "lockstep|realtime", "lockstep (reproducible) or realtime (wall clock)"},
    {"step_ms", SWARM_K::T::kReal, 10, 0.01, 10000, "", "realtime: wall milliseconds per step at time_scale 1"},
    {"time_scale", SWARM_K::T::kReal, 1, 0.001, 1000, "", "realtime: 2 runs twice as fast as the wall clock"},
    {"answer_timeout", SWARM_K::T::kReal, 30, 0.1, 1e6, "",
     "lockstep: wall seconds without an answer before an agent is given up as hung"},
    {"algorithm", SWARM_K::T::kChoice, 2, 0, 0, "basic|alpha|beta|localisation|taxis|concentric|radial|axis|evolution",
     "the algorithm (robot_agent/README.md)"},
    {"alpha", SWARM_K::T::kInt, 6, 0, 10000, "", "alpha: the degree threshold"},
    {"beta", SWARM_K::T::kInt, 2, 0, SWARM_K::kMaxBeta, "", "beta: the shared-neighbour threshold"},
    {"cadence", SWARM_K::T::kInt, 100, 1, 1000000, "", "steps between two broadcasts of a robot"},
    {"comm_range", SWARM_K::T::kReal, 40, 1e-3, 1e6, "", "radio range R, centre to centre (> 2 x body_radius)"},
    {"ir_range", SWARM_K::T::kReal, 8, 0, 1e6, "", "avoidance range, centre to centre (>= 2 x body_radius)"},
    {"body_radius", SWARM_K::T::kReal, 2, 1e-3, 1e4, "", "robot body radius"},
    {"speed", SWARM_K::T::kReal, 0.01, 0, 1, "", "units per step"},
    {"turn_rate", SWARM_K::T::kReal, 1, 1e-3, 90, "", "degrees per step, on the spot"},
    {"reverse_steps", SWARM_K::T::kInt, 50, 0, 1000000, "", "avoidance: steps of reversing"},
    {"coherence_cadences", SWARM_K::T::kInt, 10, 1, 1000000, "", "disconnected longer than this many cadences: split"},
    {"sample_interval", SWARM_K::T::kInt, 1000, 1, SWARM_K::k2e40, "", "steps between two rows of metrics.csv"},
    {"check_interval", SWARM_K::T::kInt, 100, 1, SWARM_K::k2e40, "", "steps between two connectivity checks"},
    {"pose_interval", SWARM_K::T::kInt, 100, 1, SWARM_K::k2e40, "",
     "steps between two poses of poses.csv (replays, movies, MCAP); a multiple of check_interval or sample_interval",
     {}, "check_interval"},
    {"start_radius", SWARM_K::T::kReal, 0, 0, 1e6, "", "start disc radius; 0 = chosen from the swarm size"},
    {"wake_every_step", SWARM_K::T::kBool, 0, 0, 1, "", "lockstep debug: wake every agent at every step"},
    {"record_mcap", SWARM_K::T::kBool, 0, 0, 1, "", "write RUN_DIR/run.mcap (Foxglove) when the run ends"},
    {"view.pose_interval", SWARM_K::T::kInt, 10, 1, SWARM_K::k2e40, "", "steps between two poses on swarm view's stream (only while a viewer listens)"},
    {"noise.level", SWARM_K::T::kReal, 0.02, 0, 1, "", "sets message_loss, light and actuator unless set apart"},
    {"noise.message_loss", SWARM_K::T::kReal, 0.02, 0, 1, "", "loss probability (see readings.message_loss)", {},
     "noise.level"},
    {"noise.ir", SWARM_K::T::kReal, 0, 0, 1, "", "IR false readings per sensor per step (robot_agent/README.md, noise)"},
    {"noise.light", SWARM_K::T::kReal, 0.02, 0, 1, "", "light sensor false readings per step", {}, "noise.level"},
    {"noise.actuator", SWARM_K::T::kReal, 0.02, 0, 1, "", "relative error on distance and angle travelled", {},
     "noise.level"},
    {"readings.back_turn", SWARM_K::T::kChoice, 0, 0, 0, "ccw|random",
     "BACK turns by +180 degrees (ccw) or to a side drawn at random"},
    {"readings.spin_discards_decision", SWARM_K::T::kBool, 1, 0, 1, "",
     "a round ending while avoidance holds the motors loses its decision (false: kept, run after)"},
    {"readings.clock_perturbation_share", SWARM_K::T::kReal, 0.1, 0, 1, "",
     "share of rounds lengthened or shortened", {}, {}, "clock.probability"},
    {"readings.clock_perturbation_steps", SWARM_K::T::kInt, 10, 0, 1000000, "",
     "largest change of such a round, in steps (< cadence)", {}, {}, "clock.max_steps"},
    {"readings.actuator_noise", SWARM_K::T::kChoice, 0, 0, 0, "per_step|per_manoeuvre",
     "a fresh actuator error each step, or one per manoeuvre (a change of wheel speeds)"},
    {"readings.lost_after_rounds", SWARM_K::T::kInt, 1, 1, 1000, "",
     "a neighbour is lost after this many rounds unheard"},
    {"readings.message_loss", SWARM_K::T::kChoice, 0, 0, 0, "per_delivery|per_broadcast",
     "one loss draw per receiver, or one per broadcast (all receivers or none hear it)"},
    {"readings.sensor_noise", SWARM_K::T::kChoice, 0, 0, 0, "per_reading|per_decision|false_positive",
     "IR and light false readings: flips per step, flips at p per cadence, or off-to-on only"},
    {"readings.beta_count", SWARM_K::T::kChoice, 0, 0, 0, "shared|shared_plus_one",
     "BACK when the neighbours listing the lost robot are <= beta, or that count + 1 <= beta"},
    {"readings.shared_among", SWARM_K::T::kChoice, 0, 0, 0, "current|remaining",
     "shared neighbours counted over this round's list, or only those also in the last round's"},
    {"readings.neighbour_map", SWARM_K::T::kChoice, 0, 0, 0, "round|persistent",
     "lists counted: this round's messages, or also those of neighbours unheard this round"},
    {"readings.random_turn", SWARM_K::T::kChoice, 0, 0, 0, "degree_rise|new_id|reappearing_id|after_back",
     "RANDOM when k > lastK, an id never heard before appears, any id not in the last list, or k > lastK after a BACK"},
    {"readings.timeout_steps", SWARM_K::T::kInt, 0, 0, 1000000, "",
     "0: neighbours kept per round; > 0: a neighbour stays listed until unheard for this many steps"},
    {"readings.spin", SWARM_K::T::kChoice, 0, 0, 0, "on_spot|arc",
     "avoidance SPIN turns on the spot, or on an arc (the turn rate while going forward)"},
    {"initial_poses", SWARM_K::T::kList, 0, 0, 0, "", "optional [[x, y, theta_degrees], ...], one per robot", "[]"},
    {"beacon.enabled", SWARM_K::T::kBool, 0, 0, 1, "", "the light beacon is on"},
    {"beacon.x", SWARM_K::T::kReal, 0, -1e9, 1e9, "", "beacon position"},
    {"beacon.y", SWARM_K::T::kReal, 1000, -1e9, 1e9, "", "beacon position"},
    {"obstacles", SWARM_K::T::kList, 0, 0, 0, "", "[{disc: [x, y, r]}, {polygon: [[x, y], ...]}] or thesis_gaps", "[]"},
    {"faults", SWARM_K::T::kList, 0, 0, 0, "", "the fault timeline (faults.yaml)", "[]"},
    {"agent_command", SWARM_K::T::kList, 0, 0, 0, "", "each robot's program and its arguments (robot_agent/README.md)",
     "robot_agent"},
    {"group_betas", SWARM_K::T::kList, 0, 0, SWARM_K::kMaxBeta, "", "concentric: beta per group", "[7, 3, 1]"},
    {"radial_preset", SWARM_K::T::kChoice, 0, 0, 0, "topology_a|topology_b|custom", "radial: the preference matrix"},
    {"radial_betas", SWARM_K::T::kList, 0, 0, SWARM_K::kMaxBeta, "", "radial presets: own, preferred, other group",
     "[7, 3, 1]"},
    {"beta_matrix", SWARM_K::T::kList, 0, 0, SWARM_K::kMaxBeta, "", "radial, custom: [own group][lost robot's group]",
     "(from radial_preset)"},
    {"speed_ratio", SWARM_K::T::kReal, 10, -1e6, 1e6, "", "axis: > 0 red robots at speed / s; < 0 the others"},
    {"evolution.genome", SWARM_K::T::kList, 0, 0, 100, "", "integers 0..100, the same in every robot", "[]"},
    {"evolution.tf_count", SWARM_K::T::kInt, 10, 6, 100, "", "transcription factors"},
    {"evolution.promoter_threshold", SWARM_K::T::kInt, 10, 0, 101, "", "a base below this starts a gene"},
    {"evolution.max_genes", SWARM_K::T::kInt, 100, 0, 100000, "", "upper limit of genes read"},
    {"evolution.expression_rate", SWARM_K::T::kReal, 0.1, 0, 1e3, "", "an active gene adds base#10 / 100 x this"},
    {"evolution.decay", SWARM_K::T::kReal, 0.01, 0, 1, "", "subtracted from every TF each round"},
    {"evolution.diffusion_threshold", SWARM_K::T::kReal, 0.1, 0, 1, "", "TFs above it diffuse"},
    {"evolution.diffusion_fraction", SWARM_K::T::kReal, 0.2, 0, 1, "", "fraction given away per round"},
    {"evolution.switch_threshold", SWARM_K::T::kReal, 0.05, 0, 1, "", "pair difference that switches a phenotype"},
    {"evolution.speed_step", SWARM_K::T::kReal, 0.1, 0, 1e3, "", "speed factor change per round"},
    {"evolution.speed_min", SWARM_K::T::kReal, 0.1, 0, 1e3, "", "speed factor bounds (x speed)"},
    {"evolution.speed_max", SWARM_K::T::kReal, 1, 0, 1e3, "", "speed factor bounds (x speed)"},
    {"evolution.beta_step", SWARM_K::T::kReal, 1, 0, 1e4, "", "beta change per round"},
    {"evolution.beta_min", SWARM_K::T::kReal, 1, 0, 1e4, "", "beta bounds"},
    {"evolution.beta_max", SWARM_K::T::kReal, 10, 0, 1e4, "", "beta bounds"},
#undef SWARM_K
};

/// The entry of a key; a name not in the table does not compile.
consteval const KeySpec& key_spec(std::string_view name) {
  for (const KeySpec& k : kKeys) {
    if (k.name == name) return k;
  }
  throw "not a scenario key";  // reached only at compile time: a compile error
}

/// The default of a number or bool key, at compile time.
consteval double key_default(std::string_view name) { return key_spec(name).def; }

/// The default of a choice key as its enum, at compile time.
template <class E>
consteval E key_choice(std::string_view name) {
  return static_cast<E>(static_cast<int>(key_spec(name).def));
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
