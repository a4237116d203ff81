// The world's pump: DDS readers and writers around the pure World and its
// protocol Stepper (world_server/core/stepper.hpp). Everything decided here is
// decided by the Stepper: this file reads samples into Stepper::on(), carries
// out the Actions it returns, waits, and reads the World only to write it out
// (frames, snapshots, the view, progress).
#include "world_server/dds/world_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <memory>
#include <csignal>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "dds/agent_exits.hpp"
#include "dds/dds.hpp"
#include "dds/host_id.hpp"
#include "world_server/core/stepper.hpp"
#include "world_server/core/world.hpp"
#include "world_server/dds/convert.hpp"
#include "world_server/dds/discovery.hpp"
#include "world_server/dds/fault_desk.hpp"
#include "world_server/dds/run_files.hpp"
#include "world_server/dds/shards.hpp"
#include "world_server/dds/view_stream.hpp"

namespace swarm::world {
namespace {

using Clock = std::chrono::steady_clock;
using wire::Entity;
using wire::TopicKind;

/// True when a process with this PID exists on this host.
bool process_exists(long pid) { return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM; }

class Node {
 public:
  Node(const scenario::Scenario& s, const NodeOptions& opt, const std::atomic<bool>& stop)
      : s_(s),
        opt_(opt),
        stop_(stop),
        world_(s),
        n_(world_.size()),
        shard_size_(std::max(1, opt.shard_size)),
        shards_(make_shards(opt, n_, shard_size_)),
        // Writers only the world may have carry the run's mark, so that readers
        // can tell them from a stray or forging writer of the same topic.
        key_(wire::run_key_from_env()),
        mark_(wire::mark(key_, wire::kWorldRole, pp0())),
        t_snap_(wire::make_topic(pp0(), TopicKind::kSnapshot)),
        // Never blocks (max_blocking_time 0, as the frame writers): snapshot() waits for room itself.
        snap_writer_(wire::make_writer(pp0(), t_snap_.get(), TopicKind::kSnapshot, "", mark_, 0)),
        view_(pp0(), t_snap_.get(), s.view_pose_interval, mark_),  // swarm view's poses, only while one listens
        frame_writers_(make_frame_writers(shards_, n_, shard_size_, key_)),
        desk_(pp0(), key_),
        waitset_(make_waitset()),
        exits_(opt.run_dir),
        progress_(opt.run_dir),
        core_(world_, s, shard_size_,
              StepperOptions{host_id(), process_exists, opt.defer_deliveries, opt.startup_timeout_s, 30.0, 60.0}, now()) {}

  int run();

 private:
  dds_entity_t pp0() const { return shards_[0].pp.get(); }
  /// Seconds on the steady clock since this node began (the Stepper's time).
  double now() const { return std::chrono::duration<double>(Clock::now() - origin_).count(); }
  double wall() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }

  /// One waitset over every shard's readers and the fault desk (a waitset
  /// owned by the library may hold conditions of several domains). Each
  /// condition's attach argument says what it watches (kind_of, shard_of).
  Entity make_waitset() {
    Entity ws(dds_create_waitset(DDS_CYCLONEDDS_HANDLE), "dds_create_waitset");
    auto attach = [&](dds_entity_t reader, dds_attach_t arg) {
      const dds_entity_t cond = wire::check(dds_create_readcondition(reader, DDS_ANY_STATE), "readcondition");
      wire::check(dds_waitset_attach(ws.get(), cond, arg), "dds_waitset_attach");
    };
    for (std::size_t k = 0; k < shards_.size(); ++k) {
      attach(shards_[k].cmd_reader.get(), attach_arg(kCommands, k));
      attach(shards_[k].hello_reader.get(), attach_arg(kHellos, k));
    }
    attach(desk_.reader(), attach_arg(kDesk, 0));
    return ws;
  }

  enum Watched : dds_attach_t { kCommands = 0, kHellos = 1, kDesk = 2, kHandback = 3 };
  static dds_attach_t attach_arg(Watched w, std::size_t shard) { return static_cast<dds_attach_t>(shard) * 4 + w; }
  static Watched kind_of(dds_attach_t a) { return static_cast<Watched>(a % 4); }
  static std::size_t shard_of(dds_attach_t a) { return static_cast<std::size_t>(a / 4); }

  void wait_for(dds_duration_t timeout) {
    dds_attach_t xs[1];
    wire::check(dds_waitset_wait(waitset_.get(), xs, 1, timeout), "dds_waitset_wait");
  }

  /// Waits until a reader holds samples or `timeout` passes; the readers that
  /// hold samples are ready_ (attach arguments; empty on a timeout).
  void wait_ready(dds_duration_t timeout) {
    ready_.resize(2 * shards_.size() + 1);
    const dds_return_t n = wire::check(
        dds_waitset_wait(waitset_.get(), ready_.data(), ready_.size(), timeout), "dds_waitset_wait");
    ready_.resize(std::min(static_cast<std::size_t>(n), ready_.size()));
  }

  /// False when the frame writer's history is full (a reader that does not
  /// acknowledge: a killed agent not yet expired): the frame was not written.
  bool try_send(const Frame& f, bool answer, bool stop = false) {
    return write_frame(frame_writers_[static_cast<std::size_t>(f.robot)].get(), f, answer, stop) != DDS_RETCODE_TIMEOUT;
  }
  /// The main thread: waits (up to the topics' 10 s, as a blocking write would) while the history is full.
  void send(const Frame& f, bool answer, bool stop = false) {
    until_written([&] { return try_send(f, answer, stop); }, "frame");
  }
  /// False when the snapshot writer's history is full (the monitor is behind): nothing was written.
  bool try_snapshot(const std::vector<Event>& events, bool final = false) {
    return write_snapshot(snap_writer_.get(), world_, events, final, startup_s_, wall(), core_.dropped()) !=
           DDS_RETCODE_TIMEOUT;
  }
  /// The main thread: a snapshot, waiting for room as a blocking write would (KEEP_ALL: the
  /// world does not outrun the monitor by more than the writer's history).
  void snapshot(const std::vector<Event>& events, bool final = false) {
    until_written([&] { return try_snapshot(events, final); }, "snapshot");
  }
  template <class F>
  static void until_written(F&& attempt, const char* what) {
    const auto until = Clock::now() + std::chrono::seconds(10);
    while (!attempt()) {
      if (Clock::now() > until) throw wire::DdsError(std::string("dds_write (") + what + "): Timeout");
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }

  void publish(const std::vector<ProcessOrder>& orders) {
    for (const auto& o : orders) desk_.order(o, world_.step());
  }

  /// What the Stepper asked for: orders, frames, live faults' replies, a snapshot.
  void carry_out(const Actions& a) {
    publish(a.orders);
    for (const auto& f : a.frames) send(f, true);
    for (int i : a.woken) send(core_.frame(i), true);
    for (const auto& r : a.replies) desk_.reply(r.seq, r.reply);
    if (a.snapshot) snapshot(*a.snapshot);
  }
  void feed(Input in) { carry_out(core_.on(std::move(in), now())); }
  void take_faults() {
    for (auto& f : desk_.take()) feed(std::move(f));
  }

  void poll_hellos();
  void poll_hellos(std::size_t shard);
  void take_commands();
  void take_commands(std::size_t shard);
  void watch_publications();
  void take_exits() {
    for (const auto& e : exits_.take()) feed(ProcessExit{e.robot, e.pid, e.code});
  }
  /// Which of `robots` (restarted, their fresh process said hello) the frame writer reaches.
  void reach(const std::vector<int>& robots) {
    for (int r : robots) {
      if (writer_reaches(frame_writers_[static_cast<std::size_t>(r)].get(), core_.participant(r))) feed(input::Reached{r});
    }
  }
  /// Realtime: exits of fresh processes, fresh processes reached, restarts timed out.
  void rejoin() {
    take_exits();
    reach(core_.rejoin_candidates());
    core_.check_restarts(now());
  }
  void take_ready();
  int start_up();
  bool lockstep();
  // The lockstep hand-over in Cyclone's receive threads (Node::lockstep).
  static void on_commands(dds_entity_t, void* arg);
  void serve();
  void drain();
  void drive();
  void hand_back(Actions a);
  bool poll_finds_samples() const;
  bool send_frames(const Actions& a);
  std::optional<Actions> park(std::unique_lock<std::mutex>& lk);
  void listen_for_commands(bool on);
  void realtime_step();
  void between_ticks();
  void finish(bool interrupted);

  const scenario::Scenario& s_;
  NodeOptions opt_;
  const std::atomic<bool>& stop_;
  Clock::time_point origin_ = Clock::now();
  Clock::time_point t0_{};  ///< the first step
  double startup_s_ = 0.0;
  double cpu_at_start_ = 0.0;
  World world_;
  int n_;
  int shard_size_;
  std::vector<Shard> shards_;
  wire::RunKey key_;
  std::string mark_;
  Entity t_snap_, snap_writer_;
  ViewStream view_;
  std::vector<Entity> frame_writers_;
  FaultDesk desk_;
  Entity waitset_;
  wire::AgentExitReader exits_;
  Progress progress_;
  Stepper core_;
  std::vector<dds_attach_t> ready_;  ///< wait_ready's triggered conditions
  // Lockstep: the Stepper and everything it reads are touched only under mu_,
  // by whichever thread holds it (the main thread, or a receive thread whose
  // listener took the answers). A listener never waits for mu_ (try_lock): it
  // marks its shard pending, and whoever holds mu_ takes what is pending before
  // letting go, so no receive thread is ever held up behind a blocking write.
  struct ShardArg {
    Node* node;
    std::size_t shard;
  };
  std::mutex mu_;
  std::vector<ShardArg> shard_args_;
  std::unique_ptr<std::atomic<bool>[]> pending_;  ///< per shard: commands arrived, not yet taken
  std::atomic<int> pending_count_{0};
  bool parked_ = false;               ///< the main thread waits for answers: a listener may step on
  std::optional<Actions> handback_;   ///< what a listener left for the main thread to carry out
  std::exception_ptr listener_error_;  ///< what a listener threw (set with handback_guard_)
  dds_entity_t handback_guard_ = 0;   ///< set when handback_ is
  Entity park_ws_;                    ///< hello readers, the fault desk and handback_guard_
  std::vector<dds_entity_t> poll_conds_;  ///< read conditions of what Next::kPoll reads
};

void Node::poll_hellos() {
  for (std::size_t k = 0; k < shards_.size(); ++k) poll_hellos(k);
}

void Node::poll_hellos(std::size_t k) {
  auto& sh = shards_[k];
  const dds_entity_t reader = sh.hello_reader.get();
  wire::take_each<swarm_wire_AgentHello>(reader, 64, [&](const swarm_wire_AgentHello& h, const dds_sample_info_t& info) {
    if (info.valid_data) {
      const auto writer = wire::publisher_of(reader, info.publication_handle);
      Hello hello{h.robot, h.pid, h.host ? h.host : "", participant_of(reader, info.publication_handle),
                  partition_of(reader, info.publication_handle)};
      hello.vouched = writer && wire::hello_mark_holds(key_, h.robot, h.pid, writer->user_data, writer->participant);
      const Actions a = core_.on(input::HelloRead{k, std::move(hello)}, now());
      if (a.hello_taken) sh.instance_robot[info.instance_handle] = h.robot;
      carry_out(a);
    } else if (info.instance_state != DDS_IST_ALIVE) {
      const auto it = sh.instance_robot.find(info.instance_handle);
      if (it == sh.instance_robot.end()) return;
      const bool by_other = info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED &&
                            still_publishes(reader, core_.participant(it->second));
      feed(input::HelloGone{it->second, by_other});
    }
  });
}

void Node::take_commands() {
  for (std::size_t k = 0; k < shards_.size(); ++k) take_commands(k);
}

void Node::take_commands(std::size_t k) {
  auto& sh = shards_[k];
  wire::take_each<swarm_wire_MotionCommand>(sh.cmd_reader.get(), 256, [&](const swarm_wire_MotionCommand& m,
                                                                         const dds_sample_info_t& info) {
    if (!info.valid_data) return;
    feed(input::CommandRead{k, command_from_wire(m), [&] {
                              auto it = sh.command_writers.find(info.publication_handle);
                              if (it == sh.command_writers.end()) {
                                it = sh.command_writers
                                         .emplace(info.publication_handle,
                                                  participant_of(sh.cmd_reader.get(), info.publication_handle))
                                         .first;
                              }
                              return it->second;
                            }});
  });
}

/// Writers of the topics only the world writes that are not the world's (a
/// stray tool, another run by mistake, a forger that copied the run id): a row
/// each in events.csv. Their samples are refused where they are read (agents,
/// monitor, launchers, `swarm fault`), counted in summary.json's rejected_messages.
void Node::watch_publications() {
  if (key_.id.empty()) return;
  for (auto& sh : shards_) {
    wire::take_each<dds_builtintopic_endpoint_t>(sh.publications.get(), 64, [&](const dds_builtintopic_endpoint_t& ep,
                                                                               const dds_sample_info_t& info) {
      if (!info.valid_data || !ep.topic_name) return;
      const std::string topic = ep.topic_name;
      if (topic != wire::topic_name(TopicKind::kFrame) && topic != wire::topic_name(TopicKind::kSnapshot) &&
          topic != wire::topic_name(TopicKind::kProcess) && topic != wire::topic_name(TopicKind::kFaultReply)) {
        return;
      }
      std::string user_data;
      void* data = nullptr;
      size_t size = 0;
      if (ep.qos && dds_qget_userdata(ep.qos, &data, &size) && data) {
        user_data.assign(static_cast<const char*>(data), size);
        dds_free(data);
      }
      if (wire::mark_holds(key_, wire::kWorldRole, user_data, ep.participant_key.v)) return;
      feed(input::ForeignWriter{topic + ": a writer of participant " + wire::guid_prefix_hex(ep.participant_key.v) +
                                " without the world's mark for this run; its samples are refused"});
    });
  }
}

/// Start-up: every agent has said hello and reads its frames; the monitor
/// and a launcher listen. Returns -1 once the run starts, else the exit code.
int Node::start_up() {
  for (;;) {
    poll_hellos();
    watch_publications();
    take_exits();
    std::vector<char> reads(static_cast<std::size_t>(n_));
    for (std::size_t i = 0; i < reads.size(); ++i) reads[i] = wire::matched_readers(frame_writers_[i].get()) > 0;
    const bool stopping = stop_;
    auto st = core_.startup(now(), reads, Peers{wire::matched_readers(snap_writer_.get()) > 0, desk_.launchers()}, stopping);
    publish(st.orders);
    if (st.state == Stepper::Startup::kFailed) {
      spdlog::error("world_server: {}", st.message);
      // The launcher's summary tells the truth of a start-up that never finished:
      // how long it was waited for, how many joined and what lagged.
      WorldStats stats;
      stats.rejected = core_.rejected();
      stats.startup_s = opt_.launch_epoch_s > 0 ? epoch_now() - opt_.launch_epoch_s : now();
      stats.agents_joined = core_.present();
      stats.startup_failure = st.message;
      run_folder::write_world_stats(opt_.run_dir, stats);
      return 3;
    }
    if (st.state == Stepper::Startup::kStarted) return -1;
    if (stopping) return 0;
    wait_for(DDS_MSECS(50));
  }
}

/// What the readers that hold samples hold (wait_ready's): commands, hellos, live faults.
void Node::take_ready() {
  for (const dds_attach_t a : ready_) {
    switch (kind_of(a)) {
      case kCommands: take_commands(shard_of(a)); break;
      case kHellos: poll_hellos(shard_of(a)); break;
      case kDesk: take_faults(); break;
      case kHandback: break;  // lockstep's park(): the listeners' guard
    }
  }
}

/// Lockstep, a receive thread's listener: commands arrived on `shard`.
void Node::on_commands(dds_entity_t, void* arg) {
  auto* a = static_cast<ShardArg*>(arg);
  if (!a->node->pending_[a->shard].exchange(true)) ++a->node->pending_count_;
  a->node->serve();
}

/// Takes mu_ if it is free and does what is pending; never waits for it.
void Node::serve() {
  while (pending_count_.load() > 0 && mu_.try_lock()) {
    try {
      drain();
    } catch (...) {
      // Exceptions never cross the callback: the main thread rethrows it.
      if (!listener_error_) listener_error_ = std::current_exception();
      parked_ = false;
      dds_set_guardcondition(handback_guard_, true);
    }
    mu_.unlock();
  }
}

/// Under mu_: takes the commands of the shards marked pending and, while the
/// main thread is parked, steps on as far as the receive thread may.
void Node::drain() {
  for (std::size_t k = 0; k < shards_.size(); ++k) {
    if (pending_[k].exchange(false)) {
      --pending_count_;
      take_commands(k);
    }
  }
  if (parked_) drive();
}

/// Under mu_, parked: the lockstep sequence (Tick) in the thread that holds
/// mu_, while its Actions are frames and snapshots, written without waiting,
/// and polls that would read nothing. Anything else (process orders, fault
/// replies, polls with something to read, restarts, the end, a writer whose
/// history is full) is handed back to the main thread: those may wait, and the
/// receive threads must stay free to take the acknowledgements waited for.
void Node::drive() {
  using Next = Actions::Next;
  while (parked_) {
    Actions a = core_.on(input::Tick{}, now());
    const bool empty = a.frames.empty() && a.woken.empty() && a.orders.empty() && a.replies.empty() && !a.snapshot;
    if (a.next == Next::kPoll && empty && !poll_finds_samples()) continue;  // the poll would read nothing
    const bool mine = a.orders.empty() && a.replies.empty() &&
                      (a.next == Next::kAnswers || a.next == Next::kStepped || a.next == Next::kNone);
    if (!mine) return hand_back(std::move(a));
    if (!send_frames(a)) return;  // handed back
    if (a.snapshot && !try_snapshot(*a.snapshot)) {
      Actions rest;  // the monitor is behind: the main thread waits for room
      rest.snapshot = std::move(a.snapshot);
      rest.next = a.next;
      return hand_back(std::move(rest));
    }
    if (a.next == Next::kAnswers) return;  // still parked: the next answers step on
    if (a.next == Next::kStepped) {
      view_.maybe_publish(world_.step(), world_);  // best effort, never blocks
      progress_.maybe_write(world_.step(), s_.steps, world_.alive_count());
    }
  }
}

/// Under mu_: the main thread is to carry out `a` and do what comes next.
void Node::hand_back(Actions a) {
  parked_ = false;
  handback_ = std::move(a);
  dds_set_guardcondition(handback_guard_, true);
}

/// True when a reader that the lockstep poll (Next::kPoll) reads holds samples.
bool Node::poll_finds_samples() const {
  return std::any_of(poll_conds_.begin(), poll_conds_.end(), [](dds_entity_t c) { return dds_triggered(c) > 0; });
}

/// Under mu_, in drive(): a's frames, without waiting. A frame whose writer's
/// history is full, and every frame after it, is handed back to the main
/// thread (with what comes next), which waits for room. False when handed back.
bool Node::send_frames(const Actions& a) {
  std::vector<Frame> unsent;
  auto one = [&](const Frame& f) {
    if (!unsent.empty() || !try_send(f, true)) unsent.push_back(f);
  };
  for (const auto& f : a.frames) one(f);
  for (int i : a.woken) one(core_.frame(i));
  if (unsent.empty()) return true;
  Actions rest;
  rest.frames = std::move(unsent);
  rest.snapshot = a.snapshot;
  rest.next = a.next;
  hand_back(std::move(rest));
  return false;
}

/// The main thread, holding mu_, waits for the answers: while it is parked
/// the receive threads step on (drive). Returns what they handed back, or
/// nothing when the main thread is to Tick itself (a timeout: hung robots,
/// lapsed leases; hellos or live faults read; a stop).
std::optional<Actions> Node::park(std::unique_lock<std::mutex>& lk) {
  parked_ = true;
  drain();  // answers that came while this thread held mu_
  while (parked_) {
    lk.unlock();
    serve();  // marked while this thread let go
    ready_.resize(shards_.size() + 2);
    const dds_return_t n = wire::check(
        dds_waitset_wait(park_ws_.get(), ready_.data(), ready_.size(), DDS_MSECS(100)), "dds_waitset_wait");
    ready_.resize(std::min(static_cast<std::size_t>(n), ready_.size()));
    lk.lock();
    if (listener_error_) std::rethrow_exception(listener_error_);
    drain();
    if (!parked_) break;  // handed back
    parked_ = false;
    take_ready();  // hellos, live faults (the guard and commands are not in it)
    return std::nullopt;
  }
  dds_set_guardcondition(handback_guard_, false);
  std::optional<Actions> a = std::move(handback_);
  handback_.reset();
  return a;
}

/// Lockstep: the commands are read by listeners in Cyclone's receive threads.
void Node::listen_for_commands(bool on) {
  if (!on) {
    // Waits for a callback under way (which never waits for mu_).
    for (auto& sh : shards_) dds_set_listener(sh.cmd_reader.get(), nullptr);
    return;
  }
  pending_ = std::make_unique<std::atomic<bool>[]>(shards_.size());
  shard_args_.clear();
  for (std::size_t k = 0; k < shards_.size(); ++k) shard_args_.push_back(ShardArg{this, k});
  park_ws_ = Entity(dds_create_waitset(DDS_CYCLONEDDS_HANDLE), "dds_create_waitset");
  handback_guard_ = wire::check(dds_create_guardcondition(DDS_CYCLONEDDS_HANDLE), "dds_create_guardcondition");
  auto attach = [&](dds_entity_t cond, dds_attach_t arg) {
    wire::check(dds_waitset_attach(park_ws_.get(), cond, arg), "dds_waitset_attach");
  };
  attach(handback_guard_, attach_arg(kHandback, 0));
  auto holds_samples = [&](dds_entity_t reader) {
    poll_conds_.push_back(wire::check(dds_create_readcondition(reader, DDS_ANY_STATE), "readcondition"));
    return poll_conds_.back();
  };
  poll_conds_.clear();
  for (std::size_t k = 0; k < shards_.size(); ++k) attach(holds_samples(shards_[k].hello_reader.get()), attach_arg(kHellos, k));
  attach(holds_samples(desk_.reader()), attach_arg(kDesk, 0));
  // watch_publications() reads these only in a run with a key; without one they are never taken.
  if (!key_.id.empty()) {
    for (auto& sh : shards_) holds_samples(sh.publications.get());
  }
  for (std::size_t k = 0; k < shards_.size(); ++k) {
    std::unique_ptr<dds_listener_t, decltype(&dds_delete_listener)> l(dds_create_listener(&shard_args_[k]),
                                                                      &dds_delete_listener);
    dds_lset_data_available(l.get(), &Node::on_commands);
    wire::check(dds_set_listener(shards_[k].cmd_reader.get(), l.get()), "dds_set_listener");
    // What arrived before the listener was set: taken by the first drain() (the caller holds mu_).
    if (!pending_[k].exchange(true)) ++pending_count_;
  }
}

/// The lockstep run: the Stepper's sequence (Stepper::on(Tick)), this side
/// reading and waiting as it asks. False when a stop interrupted it.
///
/// The hand-over: answers are taken in Cyclone's receive thread that got them
/// (a listener on each shard's command reader), which steps the world on and
/// writes the next frames itself while the main thread is parked waiting for
/// answers (park, drive): a wake costs the world one thread wake-up (the
/// receive thread's, by the agent's answer), as a ddsperf ping's round trip
/// does, not two. The Stepper's sequence is the same, whichever thread runs it.
bool Node::lockstep() {
  using Next = Actions::Next;
  struct Unlisten {
    Node* node;
    ~Unlisten() { node->listen_for_commands(false); }  // after lk lets go of mu_, also on an exception
  } unlisten{this};
  std::unique_lock<std::mutex> lk(mu_);
  listen_for_commands(true);
  std::optional<Actions> handed;
  bool over = false;
  while (!stop_ && !over) {
    const Actions a = handed ? std::move(*handed) : core_.on(input::Tick{}, now());
    handed.reset();
    carry_out(a);
    switch (a.next) {
      case Next::kNone: break;
      case Next::kPoll:
        poll_hellos();
        watch_publications();
        take_faults();
        break;
      case Next::kRejoin:
        poll_hellos();
        take_exits();
        break;
      case Next::kReach: reach(a.reach); break;
      case Next::kWait: wait_for(DDS_MSECS(20)); break;
      case Next::kAnswers: handed = park(lk); break;
      case Next::kStepped:
        view_.maybe_publish(world_.step(), world_);
        progress_.maybe_write(world_.step(), s_.steps, world_.alive_count());
        break;
      case Next::kOver: over = true; break;
    }
  }
  return over;
}

void Node::realtime_step() {
  take_faults();
  publish(core_.begin_step(now()));
  take_commands();
  if (core_.poll_turn()) {
    poll_hellos();
    watch_publications();
    rejoin();
    core_.check_lapsed(now());
  }
  for (const auto& f : core_.tick_frames()) send(f, false);
}

/// Realtime, after a step: until the next tick, either sleep (deliveries go
/// out at the ticks only: commands taken then take effect at the same step as
/// commands served the moment they arrive, and the world is not woken once per
/// command, at 1,000 agents ~2,000 times a second) or serve commands as they come.
void Node::between_ticks() {
  const auto tick = origin_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(core_.next_tick_s()));
  if (opt_.defer_deliveries) {
    std::this_thread::sleep_until(tick);
    return;
  }
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(tick - Clock::now()).count();
    if (left <= 0 || stop_) break;
    wait_for(static_cast<dds_duration_t>(left));
    take_commands();
    for (const auto& f : core_.delivery_frames()) send(f, false);
  }
}

void Node::finish(bool interrupted) {
  core_.end(interrupted);
  snapshot(core_.take_events(), true);
  progress_.maybe_write(world_.step(), s_.steps, world_.alive_count(), true);
  for (const auto& f : core_.final_frames()) send(f, false, true);
  const double w = wall();
  auto rejected = core_.rejected();
  if (desk_.rejected() > 0) rejected["swarm_fault"] += desk_.rejected();
  run_folder::write_world_stats(opt_.run_dir, WorldStats{world_.step(), w, process_cpu_s() - cpu_at_start_, world_.wakes(), rejected,
                                                         core_.seed_determined() && !interrupted, startup_s_, core_.present(), ""});
  dds_wait_for_acks(snap_writer_.get(), DDS_SECS(10));
  spdlog::info("world_server: {} at step {} after {:.2f} s wall", interrupted ? "interrupted" : "completed",
               world_.step(), wall());
}

int Node::run() {
  if (const int rc = start_up(); rc >= 0) return rc;
  cpu_at_start_ = process_cpu_s();
  startup_s_ = opt_.launch_epoch_s > 0 ? epoch_now() - opt_.launch_epoch_s : 0.0;
  t0_ = Clock::now();
  spdlog::info("world_server: {} of {} agents joined, start-up {:.2f} s", n_ - core_.given_up(), n_, startup_s_);
  bool interrupted = false;
  if (s_.mode == scenario::Mode::kLockstep) {
    interrupted = !lockstep();
  } else {
    while (world_.step() < s_.steps) {
      if (stop_) {
        interrupted = true;
        break;
      }
      realtime_step();
      if (core_.snapshot_due()) {
        snapshot(core_.take_events());
      }
      view_.maybe_publish(world_.step(), world_);
      progress_.maybe_write(world_.step(), s_.steps, world_.alive_count());
      core_.advance();
      between_ticks();
    }
  }
  finish(interrupted);
  return 0;
}

}  // namespace

int run_world(const scenario::Scenario& s, const NodeOptions& opt, const std::atomic<bool>& stop) {
  auto node = std::make_unique<Node>(s, opt, stop);
  const int rc = node->run();
  // A failed start leaves DDS busy with hundreds of peers mid-discovery: its
  // teardown is not waited on (main.cpp exits at once with rc). The Node, and
  // with it every participant, was destroyed here before main could skip it.
  if (rc != 0) static_cast<void>(node.release());
  return rc;
}

}  // namespace swarm::world
