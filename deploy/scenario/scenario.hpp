// The scenario: every tunable value of a run (SPEC.md section 1), loaded and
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

namespace swarm::scenario {

/// Thrown for bad user input. what() is one line naming the file, the key and the value.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Mode { kLockstep, kRealtime };
/// The algorithm family (SPEC.md 2.2).
enum class Algorithm { kBasic, kAlpha, kBeta, kLocalisation, kTaxis, kConcentric, kRadial, kAxis, kEvolution };

/// radial: where the 3x3 preference matrix comes from (SPEC.md 2.2, thesis ch. 6.1).
enum class RadialPreset { kTopologyA, kTopologyB, kCustom };

/// beta_matrix[own group][lost robot's group].
using BetaMatrix = std::array<std::array<int, 3>, 3>;

/// The evolution-beta-algorithm's genotype-phenotype mechanism (SPEC.md 2.2,
/// thesis ch. 6.3). The thesis gives the mechanism, not its constants: every
/// value below is [chosen] unless noted.
struct Evolution {
  std::vector<int> genome;            ///< integers 0..100, the same in every robot
  int tf_count = 10;                  ///< transcription factors; the first six are structural
  int promoter_threshold = 10;        ///< a base below this starts a gene
  int max_genes = 100;                ///< upper limit of genes read (thesis: 100)
  double expression_rate = 0.1;       ///< a gene adds base#10 / 100 x this to its TF
  double decay = 0.01;                ///< subtracted from every TF per round (clamped at 0)
  double diffusion_threshold = 0.1;   ///< TFs above it diffuse (thesis: theta)
  double diffusion_fraction = 0.2;    ///< share of such a TF given away per round (thesis: gamma)
  double switch_threshold = 0.05;     ///< pair difference that switches a phenotype (thesis: lambda)
  double speed_step = 0.1;            ///< speed factor change per round (thesis: delta)
  double speed_min = 0.1;             ///< speed factor bounds (x speed)
  double speed_max = 1.0;
  double beta_step = 1.0;             ///< beta change per round
  double beta_min = 1.0;              ///< beta bounds; a robot starts at the scenario's beta
  double beta_max = 10.0;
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
/// else the level (IR defaults to 0, see SPEC.md 2.3).
struct Noise {
  double level = 0.02;
  double message_loss = 0.02;
  double ir = 0.0;
  double light = 0.02;
  double actuator = 0.02;
};

struct Beacon {
  bool enabled = false;
  double x = 0.0;
  double y = 1000.0;
};

/// Clock perturbation [chosen]: at the end of each round, with this probability,
/// the next round is lengthened or shortened by a uniform integer in
/// [-max_steps, max_steps] (ch. 3.2.4: clocks "periodically randomly altered").
struct ClockPerturbation {
  double probability = 0.1;
  int max_steps = 10;
};

struct Scenario {
  int robots = 20;
  int64_t steps = 100000;
  uint64_t seed = 1;
  Mode mode = Mode::kLockstep;
  double step_ms = 10.0;      ///< realtime: wall milliseconds per step at time_scale 1
  double time_scale = 1.0;    ///< realtime: >1 runs faster than the wall clock
  /// lockstep: wall seconds the world waits for an agent's answer before it
  /// gives the robot up as hung (robot_hung); frozen agents are excused
  double answer_timeout = 30.0;
  Algorithm algorithm = Algorithm::kBeta;
  int alpha = 6;
  int beta = 2;
  int cadence = 100;          ///< steps between two broadcasts of a robot
  double comm_range = 40.0;   ///< units, centre to centre
  double ir_range = 8.0;      ///< units, centre to centre
  double body_radius = 2.0;   ///< units
  double speed = 0.01;        ///< units per step
  double turn_rate_deg = 1.0; ///< degrees per step, on the spot
  int reverse_steps = 50;
  int coherence_cadences = 10;
  int64_t sample_interval = 1000;  ///< steps between two metrics rows
  int64_t check_interval = 100;    ///< steps between two connectivity checks (ground truth)
  double start_radius = 0.0;       ///< 0: chosen from the swarm size
  Noise noise;
  ClockPerturbation clock;
  std::vector<InitialPose> initial_poses;
  Beacon beacon;
  std::vector<Obstacle> obstacles;
  /// steps between two poses on swarm view's stream, sent only while a viewer listens
  int64_t view_pose_interval = 10;
  bool wake_every_step = false;    ///< lockstep debug: wake every agent at every step
  /// The fault timeline (scenario/faults.hpp), in the order given.
  std::vector<Fault> faults;

  // Algorithm-specific keys (SPEC.md 2.2).
  /// concentric: beta per group. Three values: group = id mod 3. Two: group 0
  /// (id mod 3 = 0, one third) takes the first, the rest (two thirds) the second.
  /// One: every robot.
  std::vector<int> group_betas = {7, 3, 1};
  /// radial: a preset built from radial_betas, or a custom beta_matrix.
  RadialPreset radial_preset = RadialPreset::kTopologyA;
  /// radial presets: {own group, preferred group, other group} (thesis ch. 6.1: 7, 2-5, 1).
  std::array<int, 3> radial_betas = {7, 3, 1};
  /// radial: beta_matrix[own group][lost robot's group]; resolved from the preset
  /// unless radial_preset is custom.
  BetaMatrix beta_matrix = radial_matrix(RadialPreset::kTopologyA, {7, 3, 1});
  /// axis: s > 0 red robots move at speed / s; s < 0 the others at speed / |s|; 0 none.
  double speed_ratio = 10.0;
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
enum Purpose : std::uint64_t { kPlacement = 1, kRadio = 2, kActuator = 3, kSensor = 4, kController = 5 };

const char* to_string(Mode m);
const char* to_string(Algorithm a);
const char* to_string(RadialPreset p);

}  // namespace swarm::scenario
