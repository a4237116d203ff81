// Faults on purpose: one entry of a scenario's `faults:` timeline, or one
// `swarm fault` command while a run goes on. Plain values, parsed and checked
// here; the world (world_server/core/faults.hpp) carries them out.
//
// An entry is a map: `at` (step; a live command may leave it out: "now"),
// optional `duration` (steps; absent: until a later entry clears it), `kind`,
// an optional `id` (a name that `clear` can use) and the kind's parameters.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace YAML {
class Node;
}

namespace swarm::scenario {

enum class FaultKind {
  kLoss,       ///< message loss: global, per sender / receiver, per link; i.i.d. or bursty
  kPartition,  ///< no radio between the sides of a line, inside/outside a disc, or between sets
  kHeal,       ///< ends partitions (all, or the one named by `target`)
  kRange,      ///< transmit range of some robots: absolute, a factor, per-robot noise, lobes
  kDelay,      ///< deliveries late by `steps` + uniform jitter; duplicates; reordering
  kKill,       ///< SIGKILL the robots' agents; with a duration they are restarted at its end
  kFreeze,     ///< SIGSTOP the agents; with a duration they are thawed at its end
  kThaw,       ///< SIGCONT frozen agents
  kRestart,    ///< kill, then a fresh process that rejoins with the same id
  kIr,         ///< IR sensors stuck on or off
  kLight,      ///< light sensor blind (reads dark)
  kWheel,      ///< one wheel slower by a factor
  kClear,      ///< ends active faults: the one with id `target`, or every one of kind `target`
};

const char* to_string(FaultKind k);

/// A set of robot ids: every robot, or the listed ones (sorted, unique).
struct RobotSet {
  bool all = true;
  std::vector<int> ids;
  bool contains(int robot) const;
  bool operator==(const RobotSet&) const = default;
};

struct Fault {
  FaultKind kind = FaultKind::kLoss;
  std::string id;                       ///< the entry's name (given, or "<kind>-<index>")
  std::int64_t at = 0;                  ///< step it takes effect; -1: as soon as the world reads it (live)
  std::optional<std::int64_t> duration; ///< steps; absent: until cleared

  /// Robots a range, delay, process, sensor or wheel fault applies to.
  RobotSet robots;

  // loss
  double p = 0.0;                       ///< i.i.d. loss probability per delivery
  bool bursty = false;                  ///< a two-state Gilbert-Elliott channel per directed link
  double p_gb = 0.0;                    ///< bursty: good -> bad per message on the link
  double p_bg = 1.0;                    ///< bursty: bad -> good per message on the link
  double loss_good = 0.0;               ///< bursty: loss probability in the good state
  double loss_bad = 1.0;                ///< bursty: loss probability in the bad state
  RobotSet senders;                     ///< loss applies to messages from these...
  RobotSet receivers;                   ///< ...to these
  std::vector<std::pair<int, int>> links;  ///< loss only on these links (empty: every link)
  bool directed = false;                ///< links are one-way (a -> b only): asymmetric links

  // partition
  enum class Split { kLine, kRegion, kSets };
  Split split = Split::kLine;
  /// line or region: the point it is drawn through / centred on; absent: the
  /// centroid of the alive robots when the fault starts.
  std::optional<Eigen::Vector2d> point;
  double angle_deg = 90.0;              ///< line: direction (degrees from +x)
  double radius = 0.0;                  ///< region: disc radius
  std::vector<std::vector<int>> sets;   ///< sets: robots not listed form one more set

  // range
  std::optional<double> range;          ///< absolute transmit range (units); else factor x comm_range
  double factor = 1.0;
  double range_noise = 0.0;             ///< per-robot range drawn once, uniform in [1 - n, 1 + n] x range
  int lobes = 0;                        ///< direction-dependent: range x (1 + amplitude cos(lobes x bearing))
  double amplitude = 0.0;

  // delay
  std::int64_t delay = 0;               ///< steps
  std::int64_t jitter = 0;              ///< extra steps, uniform in [0, jitter]
  double duplicate = 0.0;               ///< probability a delivery arrives twice (second copy jittered again)
  bool reorder = false;                 ///< each frame's deliveries in random order

  // ir
  bool stuck_on = true;                 ///< ir: stuck on (true) or off
  // wheel
  bool left_wheel = true;               ///< wheel: which one (else the right)
  double wheel_factor = 0.5;            ///< wheel: its speed is multiplied by this

  // clear / heal / thaw
  std::string target;                   ///< clear: an id or a kind name; heal: a partition's id (empty: all)

  std::string yaml;                     ///< the entry as one YAML flow map (as given, checked)
};

/// Reads one entry. `origin` names the source (a file, "swarm fault") and `key`
/// the entry ("faults[3]") in errors; ids must be below `robots`. `index`
/// numbers default ids. `live`: `at` may be absent (then -1). Throws ScenarioError.
Fault parse_fault(const YAML::Node& n, const std::string& origin, const std::string& key, int robots, int index,
                  bool live);

/// One live command: "KIND key=value ..." words (values read as YAML) or one
/// YAML flow map. Throws ScenarioError naming `origin`.
Fault parse_fault_words(const std::vector<std::string>& words, const std::string& origin, int robots, int index);

/// Reads a comma list of ids and inclusive ranges, "0-9,12,20-29" (empty: no
/// ids): sorted, all in 0..robots-1. Throws std::invalid_argument naming the
/// offending part: malformed, a reversed range, outside the run, an id twice.
std::vector<int> parse_id_list(const std::string& text, int robots);

/// Reads "0-9,12,20-29" (or "all"). Throws ScenarioError naming origin/key.
RobotSet parse_robot_set(const std::string& text, const std::string& origin, const std::string& key, int robots);

}  // namespace swarm::scenario
