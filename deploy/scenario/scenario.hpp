// The scenario: every tunable value of a run (README "Running a swarm", deploy/scenario/README.md), loaded and
// validated once, then passed around as an immutable value.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenario/faults.hpp"
#include "scenario/keys.hpp"

namespace swarm::scenario {

/// Thrown for bad user input. what() is one line naming the file, the key and the value.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Mode { kLockstep, kRealtime };
/// The algorithm family (robot_agent/README.md "The algorithms").
enum class Algorithm {
  kBasic,
  kAlpha,
  kBeta,
  kLocalisation,
  kTaxis,
  kConcentric,
  kRadial,
  kAxis,
  kEvolution
};

/// radial: where the 3x3 preference matrix comes from (robot_agent/README.md "The algorithms", thesis ch. 6.1).
enum class RadialPreset { kTopologyA, kTopologyB, kCustom };

/// beta_matrix[own group][lost robot's group].
using BetaMatrix = std::array<std::array<int, 3>, 3>;

/// The evolution-beta-algorithm's genotype-phenotype mechanism (robot_agent/README.md,
/// thesis ch. 6.3). The thesis gives the mechanism, not its constants: every
/// value below is [chosen] unless noted.
struct Evolution {
  std::vector<int> genome;       ///< integers 0..100, the same in every robot
  int tf_count{};                ///< transcription factors; the first six are structural
  int promoter_threshold{};      ///< a base below this starts a gene
  int max_genes{};               ///< upper limit of genes read (thesis: 100)
  double expression_rate{};      ///< a gene adds base#10 / 100 x this to its TF
  double decay{};                ///< subtracted from every TF per round (clamped at 0)
  double diffusion_threshold{};  ///< TFs above it diffuse (thesis: theta)
  double diffusion_fraction{};   ///< share of such a TF given away per round (thesis: gamma)
  double switch_threshold{};     ///< pair difference that switches a phenotype (thesis: lambda)
  double speed_step{};           ///< speed factor change per round (thesis: delta)
  double speed_min{};            ///< speed factor bounds (x speed)
  double speed_max{};
  double beta_step{};  ///< beta change per round
  double beta_min{};   ///< beta bounds; a robot starts at the scenario's beta
  double beta_max{};
};

/// A static obstacle. Discs use centre and radius; polygons use vertices
/// (convex, counter-clockwise, in units).
struct Obstacle {
  enum class Kind { kDisc, kPolygon };
  Kind kind = Kind::kDisc;
  Eigen::Vector2d centre{0.0, 0.0};
  double radius = 0.0;
  std::vector<Eigen::Vector2d> vertices;
};

/// Hand-placed start pose: position in units, heading in degrees (scenario) /
/// radians (here).
struct InitialPose {
  double x = 0.0;
  double y = 0.0;
  double theta_rad = 0.0;
};

/// Noise probabilities after resolution: each is the source's own value if set,
/// else the level (IR defaults to 0, see robot_agent/README.md "Noise the robot lives with").
struct Noise {
  double level{};
  double message_loss{};
  double ir{};
  double light{};
  double actuator{};
};

struct Beacon {
  bool enabled{};
  double x{};
  double y{};
};

/// Clock perturbation [chosen]: at the end of each round, with this probability,
/// the next round is lengthened or shortened by a uniform integer in
/// [-max_steps, max_steps] (ch. 3.2.4: clocks "periodically randomly altered").
/// Scenario keys readings.clock_perturbation_share and readings.clock_perturbation_steps.
struct ClockPerturbation {
  double probability{};
  int max_steps{};
};

/// Direction of the BACK U-turn (readings.back_turn).
enum class BackTurn { kCcw, kRandom };
/// How actuator error is drawn (readings.actuator_noise).
enum class ActuatorNoise { kPerStep, kPerManoeuvre };
/// How message loss is drawn (readings.message_loss).
enum class MessageLoss { kPerDelivery, kPerBroadcast };
/// How IR and light false readings are drawn (readings.sensor_noise).
enum class SensorNoise { kPerReading, kPerDecision, kFalsePositive };
/// How the beta test counts (readings.beta_count).
enum class BetaCount { kShared, kSharedPlusOne };
/// Over which neighbours shared ones are counted (readings.shared_among).
enum class SharedAmong { kCurrent, kRemaining };
/// Whose lists count (readings.neighbour_map).
enum class NeighbourMap { kRound, kPersistent };
/// What triggers a RANDOM turn (readings.random_turn).
enum class RandomTurn { kDegreeRise, kNewId, kReappearingId, kAfterBack };
/// Avoidance SPIN (readings.spin).
enum class Spin { kOnSpot, kArc };

/// Readings of the thesis where it is silent (scenario map `readings:`); each
/// default is the behaviour before these keys existed.
struct Readings {
  /// ccw: BACK always turns by +180 degrees (counter-clockwise); random: the
  /// side of the U-turn is drawn at random, one draw per BACK.
  BackTurn back_turn{};
  /// true: a round that ends while the avoidance layer holds the motors loses
  /// its decision (robot_agent/README.md "Two layers"); false: the BACK or RANDOM turn is kept, paused,
  /// and runs once avoidance lets go.
  bool spin_discards_decision{};
  /// A neighbour is counted as lost after this many consecutive rounds unheard.
  int lost_after_rounds{};
  /// per_step: a fresh error on every step (world); per_manoeuvre: one error on
  /// speed and one on turn rate, drawn when the wheel speeds change and kept
  /// until they change again ("errors of 10 % on the distance or angle travelled").
  ActuatorNoise actuator_noise{};
  /// per_delivery: one loss draw per receiver; per_broadcast: one draw per
  /// broadcast, heard by all receivers in range or by none ("loss of the entire message").
  MessageLoss message_loss{};
  /// per_reading: each sensor flips with p at each step; per_decision: each sensor
  /// flips with p / cadence at each step (p per decision period); false_positive:
  /// an off sensor turns on with p at each step, an on one is never hidden.
  SensorNoise sensor_noise{};
  /// shared: BACK when nShared <= beta (fig. 4.13); shared_plus_one: when
  /// nShared + 1 <= beta (the lost robot counted, so a cut vertex, one shared
  /// neighbour, is prevented only for beta >= 2, as ch. 4.2.3's prose says).
  BetaCount beta_count{};
  /// current: nShared over this round's Nlist, newcomers included; remaining:
  /// only over neighbours in both the last round's list and this one's.
  SharedAmong shared_among{};
  /// round: only this round's messages give lists; persistent: a neighbour unheard
  /// this round still gives its last list (until it times out).
  NeighbourMap neighbour_map{};
  /// degree_rise: RANDOM when k > lastK (fig. 4.13); new_id: when an id never heard
  /// before is in the list; reappearing_id: when any id not in the last list is;
  /// after_back: when k > lastK and the robot's last reaction was a BACK (it was
  /// reconnecting: ch. 4.2.1, "then as soon as it receives a message it chooses a
  /// new random heading").
  RandomTurn random_turn{};
  /// 0: a neighbour is listed for the round it was heard in (and lost after
  /// lost_after_rounds rounds unheard); > 0: a per-neighbour timer in steps, listed
  /// while heard within the last timeout_steps steps (immune to clock jitter).
  int timeout_steps{};
  /// on_spot: SPIN turns on the spot; arc: SPIN turns at the turn rate while going forward.
  Spin spin{};
};

/// Every member of a scalar key has its default from the key's row
/// (keys.hpp), set by Scenario's constructor; a member of a list key has its
/// default as its initializer (the row's def_text, checked by keys_test). A
/// part built alone (scenario::Evolution{}) is zeroes: take defaults().evolution.
struct Scenario {
  Scenario();

  int robots{};
  int64_t steps{};
  uint64_t seed{};
  Mode mode{};
  double step_ms{};     ///< realtime: wall milliseconds per step at time_scale 1
  double time_scale{};  ///< realtime: >1 runs faster than the wall clock
  /// lockstep: wall seconds the world waits for an agent's answer before it
  /// gives the robot up as hung (robot_hung); frozen agents are excused
  double answer_timeout{};
  Algorithm algorithm{};
  int alpha{};
  int beta{};
  int cadence{};           ///< steps between two broadcasts of a robot
  double comm_range{};     ///< units, centre to centre
  double ir_range{};       ///< units, centre to centre
  double body_radius{};    ///< units
  double speed{};          ///< units per step
  double turn_rate_deg{};  ///< degrees per step, on the spot
  int reverse_steps{};
  int coherence_cadences{};
  int64_t sample_interval{};  ///< steps between two metrics rows
  int64_t check_interval{};   ///< steps between two connectivity checks (ground truth)
  int64_t pose_interval{};    ///< steps between two poses of poses.csv (unset: check_interval)
  double start_radius{};      ///< 0: chosen from the swarm size
  Noise noise;
  ClockPerturbation clock;  ///< readings.clock_perturbation_share / _steps
  Readings readings;
  std::vector<InitialPose> initial_poses;
  Beacon beacon;
  std::vector<Obstacle> obstacles;
  bool wake_every_step{};  ///< lockstep debug: wake every agent at every step
  bool record_mcap{};      ///< write RUN_DIR/run.mcap (swarm export) when the run ends
  /// The robot program and its own arguments (scenario/agent_command.hpp).
  std::vector<std::string> agent_command = std::vector<std::string>(
      1, "robot_agent");  // (1, ...): GCC 12 warns falsely on an initializer list here
  /// Steps between two poses on swarm view's stream, sent only while a viewer listens.
  std::int64_t view_pose_interval{};
  /// The fault timeline (scenario/faults.hpp), in the order given.
  std::vector<Fault> faults;

  // Algorithm-specific keys (robot_agent/README.md "The algorithms").
  /// concentric: beta per group. Three values: group = id mod 3. Two: group 0
  /// (id mod 3 = 0, one third) takes the first, the rest (two thirds) the second.
  /// One: every robot.
  std::vector<int> group_betas = {7, 3, 1};
  /// radial: a preset built from radial_betas, or a custom beta_matrix.
  RadialPreset radial_preset{};
  /// radial presets: {own group, preferred group, other group} (thesis ch. 6.1: 7, 2-5, 1).
  std::array<int, 3> radial_betas = {7, 3, 1};
  /// radial: beta_matrix[own group][lost robot's group]; resolved from the preset
  /// unless radial_preset is custom.
  BetaMatrix beta_matrix = radial_matrix(RadialPreset::kTopologyA, {7, 3, 1});
  /// axis: s > 0 red robots move at speed / s; s < 0 the others at speed / |s|; 0 none.
  double speed_ratio{};
  Evolution evolution;

  /// The matrix of a preset: A each group prefers the next, cyclically; B a
  /// chain 0-1-2, group 1 preferred by both others and preferring both [chosen].
  static BetaMatrix radial_matrix(RadialPreset preset, const std::array<int, 3>& betas);

  /// The coherence constant in steps (coherence_cadences x cadence).
  int64_t coherence_steps() const { return int64_t{coherence_cadences} * cadence; }
  double turn_rate_rad() const;
  /// Start disc radius actually used (start_radius, or a size-based default).
  double effective_start_radius() const;
};

/// The key table as JSON (`swarm keys --json`), the description the tools
/// outside C++ read: [{"name", "type" (int, real, bool, choice, list), "default"
/// (as the written scenario has it), "lo", "hi" (numbers), "choices" (a
/// choice's names), "doc", "follows", "alias" (when set)}, ...].
std::string keys_json();

/// The key table as text, one key a line (`swarm keys`).
std::string keys_text();

/// The obstacles of `obstacles: thesis_gaps`.
std::vector<Obstacle> thesis_gaps();

/// The default scenario (every key at its default), built once.
const Scenario& defaults();

/// Checks every value against the key table's bounds and the rules that tie
/// keys together; throws ScenarioError ("ORIGIN: key 'K': value 'V': why").
/// Called by load() and by every core that takes a Scenario, so that a
/// Scenario built in code is checked too.
void validate(const Scenario& s, const std::string& origin = "(scenario)");

/// Loads a scenario file (may be empty: all defaults), then applies overrides
/// "a.b=value" (value read as YAML), then validates. Throws ScenarioError.
Scenario load(const std::optional<std::string>& path, const std::vector<std::string>& overrides);

/// Same, from YAML text; `origin` names the source in error messages.
Scenario load_text(const std::string& yaml_text, const std::string& origin,
                   const std::vector<std::string>& overrides = {});

/// The fully resolved scenario as YAML: loading it gives back an equal scenario.
std::string to_yaml(const Scenario& s);

/// Seed of a generator for one purpose (and robot), derived from the run seed,
/// so that every random stream of a run is fixed by the seed alone.
std::uint64_t derive_seed(std::uint64_t run_seed, std::uint64_t purpose, std::uint64_t robot = 0);

/// Purposes of the derived generators.
enum Purpose : std::uint64_t {
  kPlacement = 1,
  kRadio = 2,
  kActuator = 3,
  kSensor = 4,
  kController = 5
};

const char* to_string(Mode m);
const char* to_string(Algorithm a);
const char* to_string(RadialPreset p);
const char* to_string(BackTurn b);
const char* to_string(ActuatorNoise a);
const char* to_string(MessageLoss m);

}  // namespace swarm::scenario
