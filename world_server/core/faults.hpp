// The world's fault engine: the state of the faults on purpose (deploy/scenario/
// faults.hpp) that are scheduled or in force, and the questions the World asks
// it (is this link cut, lost, delayed; how far does this robot transmit; which
// sensor or wheel is forced). Pure C++, no DDS; owned by World (world.hpp), which
// starts and ends the entries and carries out their consequences.
//
// Determinism: every draw comes from generators seeded by
// scenario::derive_seed(seed, kFault*Purpose, entry sequence number), drawn in a
// fixed order (sender, then receivers ascending; robots ascending at a start).
// With no entry in force the engine draws nothing and the World takes its
// fault-free paths unchanged.
//
// Choices where the brief is silent:
// - A broadcast under radio faults: candidates within the sender's transmit
//   range (range faults), one radio_rng_ draw each for noise.message_loss (as
//   radio_receivers), then partition and frozen receivers drop it (no more
//   draws), then every applicable loss entry draws (bursty: state, then loss).
// - delay d: a delivery is read d (+ jitter) steps later than without the fault
//   (broadcast at s: in the frame of step s + 1 + d + j). Duplicates draw their
//   own jitter. Deliveries in flight to a robot are dropped when it dies, and at
//   release when it is dead or frozen. The latest started delay / range entry
//   covering a robot is the one that applies to it.
// - kill without duration, restart, thaw, heal and clear act at once and stay
//   no entry in force (only fault_started). Ending a kill-with-duration early
//   (clear) restarts at once; ending a freeze thaws the robots it froze; a thaw
//   that leaves a freeze entry with no robot frozen by it ends that entry.
// - revive() of a robot awaiting a restart also unfreezes it (a new process).
#pragma once

#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "scenario/faults.hpp"
#include "world_server/core/medium.hpp"

namespace swarm::world {

/// Purposes of the fault generators (passed to scenario::derive_seed; far from
/// scenario::Purpose's values, which this library may not extend).
inline constexpr std::uint64_t kFaultLossPurpose = 101;
inline constexpr std::uint64_t kFaultRangePurpose = 102;
inline constexpr std::uint64_t kFaultDelayPurpose = 103;

/// What the DDS edge must do to a robot's agent process.
struct ProcessOrder {
  enum class Action { kKill, kStop, kCont, kRestart };
  int robot = -1;
  Action action = Action::kKill;
  bool operator==(const ProcessOrder&) const = default;
};

const char* to_string(ProcessOrder::Action a);

/// The kind's name ("loss", ...): scenario::to_string(FaultKind), which `clear` matches.
const char* fault_kind_name(scenario::FaultKind k);
/// Membership in a RobotSet (also for an unsorted id list).
bool in_set(const scenario::RobotSet& s, int robot);

/// One entry in force.
struct FaultEntry {
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
  scenario::Fault f;
  std::uint64_t seq = 0;          ///< schedule order (seeds its generator)
  std::int64_t start = 0;         ///< step it started
  std::int64_t end = kNever;      ///< step it ends (start + duration)
  std::mt19937_64 rng;            ///< loss / range noise / delay draws
  std::vector<int> side;          ///< partition: side of every robot, fixed at the start
  std::vector<double> noise;      ///< range: per-robot factor, drawn at the start (1 outside robots)
  std::unordered_map<std::uint64_t, bool> bad;  ///< bursty loss: directed link -> in the bad state
  std::vector<int> affected;      ///< kill / freeze: robots it acted on
};

class FaultEngine {
 public:
  FaultEngine() = default;
  FaultEngine(int robots, std::uint64_t seed, double comm_range);

  /// Adds an entry to the timeline. at < 0 means `now`; an entry whose step has
  /// passed starts at the next begin.
  void schedule(scenario::Fault f, std::int64_t now);
  /// An entry scheduled for `now` or earlier waits to start.
  bool has_due(std::int64_t now) const;
  /// Removes and returns the earliest due entry (by step, then schedule order).
  std::pair<scenario::Fault, std::uint64_t> pop_due();
  std::size_t scheduled() const { return pending_.size(); }

  /// Puts an entry in force at `now`: fixes partition sides (alive robots'
  /// centroid when no point is given) and draws range noise.
  FaultEntry& activate(scenario::Fault f, std::uint64_t seq, std::int64_t now, std::span<const Pose> poses,
                       std::span<const std::uint8_t> alive);
  const std::vector<FaultEntry>& active() const { return active_; }
  FaultEntry& entry(std::size_t k) { return active_[k]; }
  /// Index of the first entry in force whose end has come, or -1.
  int expired(std::int64_t now) const;
  /// Takes an entry out of force.
  FaultEntry remove(std::size_t k);

  // ------------------------------------------------------------ robots
  bool frozen(int i) const { return frozen_by_[static_cast<std::size_t>(i)] != kNone; }
  /// seq of the freeze entry that froze robot i (kNone: not frozen).
  std::uint64_t frozen_by(int i) const { return frozen_by_[static_cast<std::size_t>(i)]; }
  void set_frozen(int i, std::uint64_t by);
  bool any_frozen() const { return frozen_count_ > 0; }
  bool awaiting(int i) const { return awaiting_[static_cast<std::size_t>(i)] != 0; }
  void set_awaiting(int i, bool on) { awaiting_[static_cast<std::size_t>(i)] = on ? 1 : 0; }
  std::vector<int> awaiting_list() const;
  static constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();

  // ------------------------------------------------------------ radio
  /// A loss, partition, range or delay entry is in force, or a robot is frozen:
  /// the World must take its fault path for broadcasts.
  bool radio() const { return radio_entries_ > 0 || frozen_count_ > 0; }
  /// Radius to query around sender s (its largest transmit range over bearings).
  double reach(int s) const;
  /// Whether r is within s's transmit range (direction-dependent). Exact also
  /// for a sender without a range entry (distance <= comm_range).
  bool hears(int s, int r, std::span<const Pose> poses) const;
  /// The transmit range of s towards r (bearing of r relative to s's heading).
  double range_towards(int s, int r, std::span<const Pose> poses) const;
  /// A partition in force puts s and r on different sides.
  bool cut(int s, int r) const;
  /// Runs every loss entry that applies to s -> r (each draws, in start order);
  /// true when any of them loses the delivery.
  bool lost(int s, int r);
  /// The delay entry for deliveries to r (the latest started covering r), or null.
  FaultEntry* delay_for(int r);

  // ------------------------------------------------------------ sensors, wheels
  bool sensors() const { return sensor_entries_ > 0; }
  bool wheels() const { return wheel_entries_ > 0; }
  /// Forces robot i's readings (after noise) as the ir and light entries say.
  void sense(int i, IrReading& ir, bool& lit) const;
  /// Multiplies robot i's commanded wheel speeds by the wheel entries' factors.
  void wheel(int i, double& left, double& right) const;

 private:
  struct Pending {
    scenario::Fault f;
    std::int64_t at = 0;
    std::uint64_t seq = 0;
  };
  void rebuild();  // per-robot caches after a change of the entries in force

  int n_ = 0;
  std::uint64_t seed_ = 0;
  double comm_range_ = 0.0;
  std::uint64_t next_seq_ = 0;
  std::vector<Pending> pending_;   // sorted by (at, seq)
  std::vector<FaultEntry> active_; // in start order
  std::vector<std::uint64_t> frozen_by_;
  std::vector<std::uint8_t> awaiting_;
  int frozen_count_ = 0;
  int radio_entries_ = 0;
  int sensor_entries_ = 0;
  int wheel_entries_ = 0;
  std::vector<int> range_of_;  // index in active_ of robot i's range entry, -1: none
  std::vector<int> delay_of_;  // index in active_ of the delay entry for deliveries to i, -1: none
};

}  // namespace swarm::world
