// The world's protocol with its agents, free of DDS and of clocks: who has
// joined, whose lease lapsed, who is frozen, restarting or lost, the lockstep
// barrier, and the realtime tick and heartbeat schedule (README "lockstep",
// "realtime", "Faults on purpose").
//
// Events in (a hello, a hello gone, a command, a process exit, the time),
// actions out (frames to send, process orders to publish, snapshots due,
// robots declared lost or hung, which become World events). The DDS edge
// (world_server/dds/world_node.cpp) only moves these over the wire and waits;
// the unit tests (tests/unit/world/stepper_test.cpp) drive the same object with
// hand-made events and a hand-made clock.
//
// Time: every `now_s` is seconds on one monotonic clock of the caller's
// choosing (the edge: seconds since it started). The stepper never reads a
// clock; a decision taken on that time (a robot lost, hung or given up, a
// failed restart) clears seed_determined().
//
// Threads: one; the World is the caller's and is mutated only through the
// calls below while the stepper lives.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "scenario/scenario.hpp"
#include "world_server/core/live_faults.hpp"
#include "world_server/core/world.hpp"

namespace swarm::world {

/// A DDS participant's network-wide identity (its GUID prefix), as bytes.
using ParticipantId = std::array<unsigned char, 16>;

/// An agent's hello, as read from the wire.
struct Hello {
  int robot = -1;
  long pid = 0;
  std::string host;           ///< the agent's host_id() (hostname + network namespace)
  ParticipantId participant{};  ///< who wrote it
  std::string partition;      ///< the partition it was written in (robot i: "r<i>")
  bool vouched = true;        ///< its writer carries the launcher's HMAC for this robot, pid and participant
};

/// An agent process that exited, as its launcher reports it.
struct ProcessExit {
  int robot = -1;
  long pid = 0;
  int code = 0;  ///< exit code, or 128 + signal
};

/// Who else the world must reach before the first step.
struct Peers {
  bool monitor = false;         ///< the snapshot writer reaches a reader
  std::uint32_t launchers = 0;  ///< readers of process orders
};

struct StepperOptions {
  /// This host's host_id(): a robot whose hello came from it has a process the
  /// world can look at (a lapsed lease is then a starved process, not a dead one).
  std::string this_host;
  /// True when a process with this PID exists on this host.
  std::function<bool(long pid)> process_exists;
  /// Realtime: deliveries wait for the receiver's next decision (--realtime-delivery at-decision).
  bool defer_deliveries = true;
  double startup_timeout_s = 120.0;
  /// A thawed robot's lease may lapse this long while its process comes back.
  double thaw_excuse_s = 30.0;
  /// A restart without a fresh process after this long is given up.
  double restart_timeout_s = 60.0;
};

// ------------------------------------------------- what reaches the protocol
namespace input {
/// A hello read on `shard` (a valid sample).
struct HelloRead {
  std::size_t shard = 0;
  Hello hello;
};
/// Robot's hello instance is no longer alive (Stepper::on_hello_gone).
struct HelloGone {
  int robot = -1;
  bool disposed_by_other = false;
};
/// A motion command read on `shard`; `writer` names the participant that wrote it.
struct CommandRead {
  std::size_t shard = 0;
  Command command;
  std::function<ParticipantId()> writer;
};
/// A restart's fresh process is reached by its frame writer (asked for by Actions::reach).
struct Reached {
  int robot = -1;
};
/// A live fault (swarm fault). `from_cli`: its writer carries swarm fault's mark
/// for this run; else it is refused, `sender` naming its participant.
struct LiveFault {
  std::int64_t seq = 0;
  std::string yaml;
  bool from_cli = true;
  std::string sender;
};
/// A writer of a topic only the world writes, without the world's mark: `detail` says whose.
struct ForeignWriter {
  std::string detail;
};
/// The edge's turn: the lockstep sequence goes on as far as it can without the
/// edge (next says what the edge is to read or wait for before the next Tick).
struct Tick {};
}  // namespace input

/// Everything the edge hands the Stepper (Stepper::on).
using Input = std::variant<input::HelloRead, input::HelloGone, ProcessExit, input::CommandRead, input::Reached,
                           input::LiveFault, input::ForeignWriter, input::Tick>;

/// What the edge is to do after one input, in this order: frames out, orders out,
/// replies out, the snapshot out; then what `next` asks.
struct Actions {
  struct Reply {
    std::int64_t seq = 0;
    LiveFaultReply reply;
  };
  std::vector<ProcessOrder> orders;  ///< to publish (before the frames)
  std::vector<Frame> frames;         ///< to send again (a lapsed robot back: the frame it waits on)
  std::vector<int> woken;            ///< lockstep: send Stepper::frame(i) to each, its answer awaited
  bool hello_taken = false;          ///< HelloRead: not rejected (its instance is that robot's)
  std::vector<Reply> replies;        ///< answers to live faults
  /// A snapshot is due after this step's commands: the events since the last one.
  std::optional<std::vector<Event>> snapshot;
  /// Lockstep, after a Tick: what the edge does before the next Tick.
  enum class Next {
    kNone,     ///< not a Tick (or realtime): nothing asked
    kPoll,     ///< read every hello reader, the foreign writers and the live faults
    kRejoin,   ///< a restart is waited for: read the hellos and the process exits
    kReach,    ///< ask whether each of `reach` is reached (input::Reached)
    kWait,     ///< wait a little (a restart is still waited for)
    kAnswers,  ///< wait for answers: read what the readers hold (commands, hellos, live faults)
    kStepped,  ///< the step is done (its snapshot out): the view and the progress may read the world
    kOver,     ///< every step is done: end the run
  };
  Next next = Next::kNone;
  std::vector<int> reach;  ///< kReach: restarted robots whose fresh process said hello
};

class Stepper {
 public:
  /// Start-up begins at `now_s`. `shard_size`: agents per DDS domain (robot
  /// i's hello and commands belong to shard i / shard_size).
  Stepper(World& world, const scenario::Scenario& s, int shard_size, StepperOptions opt, double now_s);

  // ------------------------------------------------------ the one entry point
  /// One input at `now_s`; the edge carries out what comes back. In lockstep
  /// the edge's loop is: Tick, carry out, do what `next` says (feeding what it
  /// reads back in), Tick again, until kOver or a stop (then end()). The calls
  /// below are the steps of that sequence, public for the unit tests; the edge
  /// uses on(), startup(), the realtime schedule and end().
  Actions on(Input in, double now_s);
  /// The events recorded since the last snapshot, for a snapshot the edge writes
  /// (realtime's, the final one).
  std::vector<Event> take_events() { return world_.drain_events(); }

  // ------------------------------------------------------------ membership
  enum class HelloVerdict {
    kRejected,  ///< not vouched for, names a robot outside the run or the shard, or was written in another partition
    kJoined,    ///< the robot's first hello
    kRepeat,    ///< the same process again, nothing to do
    kBack,      ///< the same process after its instance went away (a lapsed lease)
    kRejoined,  ///< a fresh process for a robot awaiting a restart
    kClaimed,   ///< a second process claims a robot that has one (rejected)
  };
  /// A hello read on `shard`. kRejected and kClaimed are counted as rejected
  /// swarm_hello messages. A kBack in lockstep may return the frame the robot
  /// was waiting on, to be sent again (what was written while unmatched is lost).
  HelloVerdict on_hello(std::size_t shard, const Hello& h, const Frame** resend = nullptr);
  /// Robot's hello instance is no longer alive. `disposed_by_other`: it was
  /// disposed while the robot's own writer is still matched (rejected). Else,
  /// after start-up: a live local process (or an excused one) has lapsed and is
  /// waited for, in realtime a silent local process is lost until it is back,
  /// any other is lost.
  void on_hello_gone(int robot, bool disposed_by_other, double now_s);
  /// An agent process exited. Before the first step: that robot is given up
  /// (robot_lost at step 0). After: a restart's fresh process that dies is a
  /// failed restart. Reports about another process than the robot's are ignored.
  void on_exit(const ProcessExit& e);

  /// True when a command read on `shard` for `robot` comes from the process
  /// that said hello as it. `writer_participant` is asked only when the robot
  /// is one of the shard's and has said hello.
  bool owns(std::size_t shard, int robot, const std::function<ParticipantId()>& writer_participant) const;
  /// A motion command read on `shard`: checked (owner, well-formed), then in
  /// lockstep kept as this step's answer, in realtime applied at once.
  void on_command(std::size_t shard, Command c, const std::function<ParticipantId()>& writer_participant);

  /// A robot whose lease lapsed is lost once its process is gone after all.
  void check_lapsed(double now_s);

  // --------------------------------------------------------------- start-up
  enum class Startup { kWaiting, kStarted, kFailed };
  struct StartupStatus {
    Startup state = Startup::kWaiting;
    std::string message;               ///< kFailed: why, one line
    std::vector<ProcessOrder> orders;  ///< robots not ready by the timeout: killed
  };
  /// Called until it returns kStarted or kFailed. `reads_frames[i]`: robot
  /// i's frame writer reaches a reader. The run starts when every robot not
  /// given up has said hello and reads its frames and the peers are there; at
  /// the start-up timeout without the missing ones (robot_lost at step 0).
  /// `stopping`: a stop was asked; the caller ends, no timeout is applied.
  StartupStatus startup(double now_s, const std::vector<char>& reads_frames, const Peers& peers, bool stopping = false);
  bool started() const { return started_; }
  /// Robots given up before the first step.
  int given_up() const { return given_up_count_; }

  // ------------------------------------------------------------- every step
  /// True once every poll_interval steps (lockstep 100, realtime 10): time to
  /// read hellos (and, in lockstep, live faults).
  bool poll_turn();
  /// Starts and ends this step's faults; returns the process orders to publish.
  std::vector<ProcessOrder> begin_step(double now_s);
  /// Snapshot after this step's commands (lockstep.hpp snapshot_due).
  bool snapshot_due() const;
  /// Moves the world one step; realtime: schedules the next tick.
  void advance();

  // ------------------------------------------------------ restarts (both modes)
  /// Restarts asked and not yet back nor given up (lockstep waits for them).
  bool restarts_pending() const { return !restart_asked_.empty(); }
  /// Robots whose fresh process said hello, not yet taken back; the edge calls
  /// on_reached() for those its frame writer reaches.
  std::vector<int> rejoin_candidates();
  /// The world's frames reach robot's fresh process: it is back ("restarted").
  void on_reached(int robot);
  /// Gives up restarts that no fresh process answered within restart_timeout_s.
  void check_restarts(double now_s);

  // ---------------------------------------------------------- lockstep barrier
  /// Wakes the robots due at this step and arms the barrier: the frames to
  /// send are frame(i) for the returned robots (ascending).
  const std::vector<int>& wake_due(double now_s);
  /// The frame robot was last sent in lockstep.
  const Frame& frame(int robot) const;
  /// True when no due robot that is alive is still waited for.
  bool barrier_done() const;
  /// Robots due and not answered after answer_timeout (not excused) are hung:
  /// robot_hung, lost; returns the kill orders to publish.
  std::vector<ProcessOrder> check_hung(double now_s);
  /// The answers take effect in robot id order; the barrier is released.
  void finish_barrier();

  // ------------------------------------------------------------------ realtime
  /// The frames to send at this tick: watched sensor changed, heartbeat due,
  /// or deliveries the receiver needs now. Wakes are counted.
  std::vector<Frame> tick_frames();
  /// Between ticks (immediate deliveries): the frames of robots that commands
  /// since the last call reached and need them now.
  std::vector<Frame> delivery_frames();
  /// When the next tick is due (seconds, the caller's clock).
  double next_tick_s() const { return next_tick_s_; }
  std::int64_t heartbeat() const { return heartbeat_; }

  // ---------------------------------------------------------------------- end
  /// Records run_completed or run_interrupted. A lockstep step cut short by a
  /// stop has its answers applied; a step done and not yet advanced is advanced.
  void end(bool interrupted);
  /// A last frame, with stop set by the caller, for every robot alive.
  std::vector<Frame> final_frames();

  // --------------------------------------------------------------- accounting
  /// Harmless leftovers (a late answer): counted, the first few recorded.
  void drop(const std::string& why);
  /// A message that claims what is not its own or is malformed, by topic.
  void reject(const char* topic, const std::string& why);
  std::uint64_t dropped() const { return dropped_; }
  const std::map<std::string, std::uint64_t>& rejected() const { return rejected_; }
  /// False once the world decided something on the wall clock.
  bool seed_determined() const { return seed_determined_; }

  bool live(int robot) const;   ///< said hello, instance alive
  int live_count() const;
  int present() const { return present_; }  ///< robots that ever said hello
  long pid(int robot) const;    ///< 0 before its hello
  const ParticipantId& participant(int robot) const;
  bool lapsed(int robot) const { return lapsed_.count(robot) != 0; }
  bool waiting(int robot) const;

 private:
  struct Member {
    bool present = false;
    bool gone = false;
    long pid = 0;
    std::string host;
    ParticipantId participant{};
  };

  std::size_t index(int robot) const;
  bool in_shard(int robot, std::size_t shard) const;
  bool local_process_alive(int robot) const;
  /// Frozen on purpose, or thawed less than thaw_excuse_s ago.
  bool excused(int robot, double now_s) const;
  void lose(int robot, double now_s);
  const Frame* back(int robot, const std::string& detail);
  void give_up(int robot, const std::string& why);
  void start(double now_s, StartupStatus& out);
  void decided_on_wall_clock() { seed_determined_ = false; }
  Actions tick(double now_s);
  void live_fault(const input::LiveFault& f, Actions& out);


  World& world_;
  const scenario::Scenario& s_;
  StepperOptions opt_;
  int n_;
  int shard_size_;
  bool lockstep_;
  std::int64_t heartbeat_;
  double period_s_;
  double startup_from_s_;

  std::vector<Member> members_;
  int present_ = 0;
  bool started_ = false;
  bool seed_determined_;
  std::vector<char> given_up_;
  int given_up_count_ = 0;
  std::int64_t next_poll_ = 0;

  std::set<int> lapsed_;                 ///< lease lapsed, process waited for
  std::map<int, double> thawed_at_;      ///< robots thawed, and when
  std::map<int, double> restart_asked_;  ///< restarts not yet back nor given up
  std::map<int, long> restart_from_pid_;  ///< the process a restart replaces
  std::vector<int> rejoined_;            ///< fresh processes said hello since rejoin_candidates()
  std::set<int> rejoining_;              ///< ... waiting for the frame writer to reach them

  std::vector<int> due_;                        ///< lockstep: robots woken this step
  std::vector<char> waiting_;                   ///< ... not answered yet
  std::vector<std::optional<Command>> answered_;
  std::vector<std::optional<Frame>> last_frame_;
  double asked_at_s_ = 0.0;

  std::vector<int> reached_;  ///< realtime: receivers of broadcasts not yet handed over
  double next_tick_s_ = 0.0;

  std::uint64_t dropped_ = 0;
  std::map<std::string, std::uint64_t> rejected_;
  int drop_events_ = 0;

  /// Where the lockstep sequence stands (on(Tick)).
  enum class Phase { kStep, kPolled, kRestarts, kRejoining, kReaching, kBarrier, kStepped };
  Phase phase_ = Phase::kStep;
  int next_fault_index_;
  std::uint64_t faults_refused_ = 0;
};

}  // namespace swarm::world
