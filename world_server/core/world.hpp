// The world's rules, free of DDS: time, bodies, sensors, the radio medium and
// who must be woken when. The DDS edge (world_server/dds) only moves these
// values on and off the wire.
//
// One step: at step s the world has sensor readings for s; the agents due at s
// answer with commands (applied in robot id order, broadcasts delivered to the
// in-range robots as they stand at s, readable from s + 1); then advance() moves
// the bodies to s + 1 and reads the sensors again.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "world_server/core/faults.hpp"
#include "world_server/core/medium.hpp"
#include "world_server/core/physics.hpp"

namespace swarm::world {

enum class Motion : std::uint8_t { kForward = 0, kTurn = 1, kReverse = 2, kStop = 3 };

struct Payload {
  int sender = -1;
  int round = 0;
  std::uint32_t flags = 0;
  std::vector<int> neighbours;
  std::vector<float> tfs;  ///< evolution: transcription factors (else empty)
  std::int64_t sent_ns = 0;  ///< the sender's monotonic clock at sending (for latency figures)
};

struct Delivery {
  std::int64_t step = 0;  ///< when it was broadcast
  Payload payload;
};

/// The robot's status as it reports it (relayed to the monitor).
struct RobotStatus {
  std::uint8_t state = 0;
  bool red = false;
  int group = 0;
  int degree = 0;
  bool insider = false;
  bool outsider = false;
  double beta = 0.0;
};

struct Command {
  int robot = -1;
  std::int64_t step = 0;
  double left = 0.0;   ///< units per step
  double right = 0.0;
  Motion motion = Motion::kStop;
  std::int64_t hold_until = 0;
  std::uint8_t wake_mask = 0x7;
  RobotStatus status;
  std::optional<Payload> broadcast;
};

struct Frame {
  int robot = -1;
  std::int64_t step = 0;
  IrReading ir;
  bool lit = false;
  double odometry_left = 0.0;
  double odometry_right = 0.0;
  std::vector<Delivery> deliveries;
};

struct Event {
  std::int64_t step = 0;
  std::string kind;
  int robot = -1;
  std::string detail;
};

struct RobotTruth {
  int robot = 0;
  Pose pose;
  bool alive = true;
  Motion motion = Motion::kStop;
  RobotStatus status;
  std::uint64_t steps[4] = {0, 0, 0, 0};  ///< cumulative robot-steps per Motion
  /// Senders whose broadcast the radio delivered to this robot within the last
  /// round (World::heard_window() steps, up to the current one), ascending.
  std::vector<int> heard;
};

/// Draws start poses: uniform in a disc of `radius`, no two bodies overlapping,
/// headings uniform; redrawn until the communication graph is connected.
/// Throws std::runtime_error when no such placement is found.
std::vector<Pose> random_start(const scenario::Scenario& s, std::mt19937_64& rng);

class World {
 public:
  explicit World(const scenario::Scenario& s);

  std::int64_t step() const { return step_; }
  int size() const { return static_cast<int>(robots_.size()); }
  bool alive(int i) const { return robots_[static_cast<std::size_t>(i)].alive; }
  int alive_count() const;

  /// Robots that must be woken at the current step: their hold ended, or a
  /// sensor they watch changed since their last frame (or all, with wake_every_step).
  std::vector<int> due() const;
  /// Realtime: robot i needs a frame now: a watched sensor changed, `heartbeat`
  /// steps passed since its last frame, or deliveries are waiting and either
  /// `defer` is false or the robot's next decision (its hold_until) is at most
  /// `margin` steps away. Deferring changes no decision: the controller reads
  /// what it heard only when it decides.
  bool needs_frame(int i, std::int64_t heartbeat, bool defer = false, std::int64_t margin = 2) const;
  /// Robots with radio deliveries waiting.
  bool has_pending(int i) const { return !robots_[static_cast<std::size_t>(i)].pending.empty(); }
  /// The frame for robot i at the current step; hands over its pending deliveries.
  Frame take_frame(int i);

  /// Checks a command; returns an empty string when it is well-formed, else why not.
  std::string validate(const Command& c) const;
  /// Applies a validated command from an alive robot at the current step.
  /// Returns the robots that a broadcast in it reached (ascending; empty without one).
  std::vector<int> apply(const Command& c);

  /// The robot's process is gone: its body stops, it is never woken again.
  void kill(int i, const std::string& why);

  /// The robot's process is back (same process after a lost lease, or a restart):
  /// it is woken at the next step with a fresh frame.
  void revive(int i, const std::string& why);

  /// Moves every body one step and reads the sensors for the new step.
  void advance();

  // ---------------------------------------------------------------- faults
  // (world_server/core/faults.hpp; the constructor schedules s.faults)
  using ProcessOrder = world::ProcessOrder;
  /// Adds an entry to the fault timeline; at == -1: at the current step (it
  /// starts at the next begin_step(), which may be the current step's).
  void schedule(scenario::Fault f);
  /// Call once at the start of each step, before due()/needs_frame()/commands:
  /// ends the entries whose duration is over, then starts the entries due at
  /// this step (in step, then schedule order). Returns what the edge must do to
  /// agent processes, in order. Calling it again in the same step starts only
  /// what was scheduled since (a live command with at == -1).
  std::vector<ProcessOrder> begin_step();
  /// Frozen robots are never due, get no frames, deliveries to them are dropped;
  /// their bodies keep their last command.
  bool frozen(int i) const { return faults_.frozen(i); }
  /// Killed by a kill-with-duration end or a restart; revive(i, ...) clears it.
  bool awaiting_restart(int i) const { return faults_.awaiting(i); }
  std::vector<int> awaiting_restart() const { return faults_.awaiting_list(); }
  /// The fault engine (entries in force, scheduled count), read-only.
  const FaultEngine& faults() const { return faults_; }

  std::vector<RobotTruth> truth() const;
  /// The steps a delivery counts in RobotTruth::heard: the last round at its
  /// longest, cadence + readings.clock_perturbation_steps.
  std::int64_t heard_window() const;
  /// Events since the previous call.
  std::vector<Event> drain_events();
  void add_event(Event e) { events_.push_back(std::move(e)); }
  std::uint64_t wakes() const { return wakes_; }
  void count_wake(std::uint64_t n) { wakes_ += n; }

 private:
  struct Robot {
    bool alive = true;
    Command command;           // the command in force
    std::int64_t hold_until = 0;
    std::uint8_t wake_mask = 0x7;
    IrReading ir;              // readings at the current step (with noise and faults)
    bool lit = false;
    IrReading raw_ir;          // readings at the current step with noise, before faults
    bool raw_lit = false;
    IrReading sent_ir;         // readings in the last frame
    bool sent_lit = false;
    bool ever_sent = false;
    std::int64_t sent_step = 0;
    double odo_left = 0.0;
    double odo_right = 0.0;
    std::uint64_t steps[4] = {0, 0, 0, 0};
    std::vector<Delivery> pending;
    std::vector<std::pair<int, std::int64_t>> heard;  // (sender, step of its last delivery here)
    std::mt19937_64 actuator_rng;
    std::mt19937_64 sensor_rng;
    double manoeuvre_v_err = 0.0;  // readings.actuator_noise per_manoeuvre: the errors of the
    double manoeuvre_w_err = 0.0;  // manoeuvre in force (drawn when the wheel speeds change)
  };

  void read_sensors();
  /// Notes that the radio delivered c.robot's broadcast to `receivers` at this step.
  void note_heard(int sender, const std::vector<int>& receivers);
  /// The radio's spatial index over the current positions, built once per step.
  const SpatialGrid& comm_grid();
  bool sensors_changed(const Robot& r) const;
  std::vector<Point> positions() const;
  // faults
  std::vector<int> broadcast_with_faults(const Command& c);
  void start_fault(scenario::Fault f, std::uint64_t seq, std::vector<ProcessOrder>& orders);
  void end_fault(std::size_t k, std::vector<ProcessOrder>& orders);
  void thaw(int i, std::vector<ProcessOrder>& orders);
  void restart(int i, const std::string& why, std::vector<ProcessOrder>& orders);
  void release_delayed();
  Event fault_event(const char* kind, const scenario::Fault& f) const;

  struct Delayed {
    std::int64_t release = 0;  // the step it lands in the robot's pending deliveries
    std::uint64_t order = 0;   // arrival order
    int robot = -1;
    Delivery delivery;
  };

  scenario::Scenario s_;
  std::unique_ptr<Physics> physics_;
  std::vector<Robot> robots_;
  std::vector<Pose> poses_;   // at the current step
  std::vector<Point> comm_points_;            // positions the radio grid indexes
  std::vector<std::uint8_t> comm_alive_;
  std::optional<SpatialGrid> comm_grid_;      // reset whenever bodies move or die
  std::int64_t step_ = 0;
  std::mt19937_64 radio_rng_;
  std::vector<Event> events_;
  std::uint64_t wakes_ = 0;
  FaultEngine faults_;
  std::vector<Delayed> delayed_;    // deliveries in flight (delay faults)
  std::uint64_t delayed_order_ = 0;
};

}  // namespace swarm::world
