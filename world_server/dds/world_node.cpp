#include "world_server/dds/world_node.hpp"

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <set>
#include <chrono>
#include <ctime>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <optional>
#include <thread>
#include <utility>

#include "dds/agent_exits.hpp"
#include "dds/dds.hpp"
#include "robot_agent/dds/host_id.hpp"
#include "world_server/core/lockstep.hpp"
#include "world_server/core/world.hpp"
#include "world_server/dds/view_stream.hpp"
#include "scenario/yaml_input.hpp"

namespace swarm::world {
namespace {

using Clock = std::chrono::steady_clock;
using wire::Entity;
using wire::TopicKind;

double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) / 1e9;
}

double epoch_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

Payload payload_from_wire(const swarm_wire_RadioPayload& p) {
  Payload out;
  out.sender = p.sender;
  out.round = p.round;
  out.flags = p.flags;
  out.sent_ns = p.sent_ns;
  out.neighbours = wire::copy_sequence<int>(p.neighbours);
  out.tfs = wire::copy_sequence<float>(p.tfs);
  return out;
}

Command command_from_wire(const swarm_wire_MotionCommand& m) {
  Command c;
  c.robot = m.robot;
  c.step = m.step;
  c.left = m.left_speed;
  c.right = m.right_speed;
  c.motion = static_cast<Motion>(m.motion);
  c.hold_until = m.hold_until;
  c.wake_mask = m.wake_mask;
  c.status.state = m.state;
  c.status.red = m.red;
  c.status.group = m.group;
  c.status.degree = m.degree;
  c.status.insider = m.insider;
  c.status.outsider = m.outsider;
  c.status.beta = m.beta;
  if (m.has_broadcast) c.broadcast = payload_from_wire(m.broadcast);
  return c;
}

/// A participant's network-wide identity.
using Guid = std::array<unsigned char, 16>;

/// Everything the world knows about the agent processes.
class Agents {
 public:
  /// `hello_readers[k]` and `command_readers[k]` serve shard k: robots
  /// k * shard_size .. (k + 1) * shard_size - 1, on their own DDS domain.
  Agents(int n, int shard_size, std::vector<dds_entity_t> hello_readers, std::vector<dds_entity_t> command_readers)
      : shard_size_(shard_size),
        hello_readers_(std::move(hello_readers)),
        command_readers_(std::move(command_readers)),
        joined_(static_cast<std::size_t>(n)) {}

  std::size_t shards() const { return hello_readers_.size(); }
  dds_entity_t command_reader(std::size_t k) const { return command_readers_[k]; }

  struct Joined {
    bool present = false;
    bool gone = false;
    long pid = 0;
    std::string host;
    Guid participant{};
  };

  /// True when robot's process runs on this host and still exists: a lapsed
  /// lease is then a starved process, not a dead one.
  bool local_process_alive(int robot) const {
    const auto& j = joined_[static_cast<std::size_t>(robot)];
    if (j.pid <= 0 || j.host != this_host()) return false;
    return ::kill(static_cast<pid_t>(j.pid), 0) == 0 || errno == EPERM;
  }

  static const std::string& this_host() {
    static const std::string h = host_id();  // hostname + network namespace
    return h;
  }

  /// Reads hello samples: joins, deaths and returns. Calls lost(robot) for each
  /// death and back(robot, detail) when a lost robot's process reappears.
  template <class Lost, class Back, class Drop>
  void poll(World& world, Lost&& lost, Back&& back, Drop&& reject) {
    for (std::size_t k = 0; k < shards(); ++k) poll_shard(k, world, lost, back, reject);
  }

  template <class Lost, class Back, class Drop>
  void poll_shard(std::size_t k, World& world, Lost&& lost, Back&& back, Drop&& reject) {
    const dds_entity_t reader = hello_readers_[k];
    auto& instances = instance_robot_[k];
    wire::take_each<swarm_wire_AgentHello>(reader, 64, [&](const swarm_wire_AgentHello& h, const dds_sample_info_t& info) {
      if (info.valid_data) {
        if (!in_shard(h.robot, k)) {
          reject("hello from robot id " + std::to_string(h.robot) + ", not in the run or not in this shard");
          return;
        }
        // Robot i says hello in partition r<i> only: with DDS Security only
        // robot i's credentials may write there, which binds the id to them.
        if (const auto part = partition_of(reader, info.publication_handle); part != wire::robot_partition(h.robot)) {
          reject("hello for robot " + std::to_string(h.robot) + " written in partition '" + part + "'");
          return;
        }
        auto& j = joined_[static_cast<std::size_t>(h.robot)];
        const auto pp = participant_of(reader, info.publication_handle);
        instances[info.instance_handle] = h.robot;
        if (!j.present) {
          j.present = true;
          j.pid = h.pid;
          j.host = h.host ? h.host : "";
          j.participant = pp;
          world.add_event(Event{world.step(), "agent_joined", h.robot,
                                "pid=" + std::to_string(h.pid) + " host=" + std::string(h.host ? h.host : "")});
          ++present_;
        } else if (j.gone && j.participant == pp) {
          // The same process again: its lease had expired (a starved host), now it is back.
          j.gone = false;
          back(h.robot, "same process (pid " + std::to_string(h.pid) + ") after its lease expired");
        } else if (j.participant != pp && world.awaiting_restart(h.robot)) {
          // A fresh process for a robot the world asked to be restarted.
          j.gone = false;
          j.pid = h.pid;
          j.host = h.host ? h.host : "";
          j.participant = pp;
          world.add_event(Event{world.step(), "agent_joined", h.robot,
                                "restart pid=" + std::to_string(h.pid) + " host=" + j.host});
          rejoined_.push_back(h.robot);
        } else if (j.participant != pp) {
          reject("second agent claims robot " + std::to_string(h.robot));
        }
      } else if (info.instance_state != DDS_IST_ALIVE) {
        auto it = instances.find(info.instance_handle);
        if (it == instances.end()) return;
        auto& j = joined_[static_cast<std::size_t>(it->second)];
        if (info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED && still_publishes(reader, j.participant)) {
          // A dispose while the robot's own hello writer is still there came from
          // someone else (the robot's own dispose comes as its writer goes).
          reject("dispose of robot " + std::to_string(it->second) + "'s hello by another process");
          return;
        }
        if (j.present && !j.gone) {
          j.gone = true;
          lost(it->second);
        }
      }
    });
  }

  /// True when a command read in shard k for `robot` comes from the process
  /// that said hello as that robot.
  bool owns(std::size_t k, int robot, dds_instance_handle_t publication) {
    if (!in_shard(robot, k)) return false;
    const auto& j = joined_[static_cast<std::size_t>(robot)];
    if (!j.present) return false;
    auto& cache = command_participant_[k];
    auto it = cache.find(publication);
    if (it == cache.end()) it = cache.emplace(publication, participant_of(command_readers_[k], publication)).first;
    return it->second == j.participant;
  }

  /// Robots whose restarted process said hello since the last call.
  std::vector<int> take_rejoined() { return std::exchange(rejoined_, {}); }
  const Guid& participant(int robot) const { return joined_[static_cast<std::size_t>(robot)].participant; }

  int present() const { return present_; }
  /// The PID robot's process said hello with (0: no hello yet).
  long pid(int robot) const { return joined_[static_cast<std::size_t>(robot)].pid; }
  /// True when robot said hello and its instance is alive.
  bool live(int robot) const {
    const auto& j = joined_[static_cast<std::size_t>(robot)];
    return j.present && !j.gone;
  }
  /// Robots present and not gone.
  int live() const {
    int n = 0;
    for (const auto& j : joined_) n += (j.present && !j.gone) ? 1 : 0;
    return n;
  }

 private:
  /// True when a writer of participant `pp` is matched by `reader` now.
  static bool still_publishes(dds_entity_t reader, const Guid& pp) {
    std::vector<dds_instance_handle_t> hs(64);
    dds_return_t n = dds_get_matched_publications(reader, hs.data(), hs.size());
    if (n > static_cast<dds_return_t>(hs.size())) {
      hs.resize(static_cast<std::size_t>(n));
      n = dds_get_matched_publications(reader, hs.data(), hs.size());
    }
    for (dds_return_t i = 0; i < n && i < static_cast<dds_return_t>(hs.size()); ++i) {
      if (participant_of(reader, hs[static_cast<std::size_t>(i)]) == pp) return true;
    }
    return false;
  }

  /// The (first) partition of a matched writer, or "" for the default one.
  static std::string partition_of(dds_entity_t reader, dds_instance_handle_t publication) {
    std::string out;
    dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
    if (!ep) return out;
    uint32_t n = 0;
    char** ps = nullptr;
    if (ep->qos && dds_qget_partition(ep->qos, &n, &ps)) {
      if (n > 0 && ps[0]) out = ps[0];
      for (uint32_t i = 0; i < n; ++i) dds_free(ps[i]);
      dds_free(ps);
    }
    dds_builtintopic_free_endpoint(ep);
    return out;
  }

  static Guid participant_of(dds_entity_t reader, dds_instance_handle_t publication) {
    Guid g{};
    dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
    if (!ep) return g;
    std::memcpy(g.data(), ep->participant_key.v, g.size());
    dds_builtintopic_free_endpoint(ep);
    return g;
  }

  bool in_shard(int robot, std::size_t k) const {
    return robot >= 0 && robot < static_cast<int>(joined_.size()) && static_cast<std::size_t>(robot / shard_size_) == k;
  }

  int shard_size_;
  std::vector<dds_entity_t> hello_readers_;
  std::vector<dds_entity_t> command_readers_;
  std::vector<Joined> joined_;
  std::map<std::size_t, std::map<dds_instance_handle_t, int>> instance_robot_;
  std::map<std::size_t, std::map<dds_instance_handle_t, Guid>> command_participant_;
  int present_ = 0;
  std::vector<int> rejoined_;
};

/// True when `writer` has matched a reader of participant `pp`.
bool writer_reaches(dds_entity_t writer, const Guid& pp) {
  std::array<dds_instance_handle_t, 16> hs{};
  const dds_return_t n = dds_get_matched_subscriptions(writer, hs.data(), hs.size());
  for (dds_return_t i = 0; i < n && i < static_cast<dds_return_t>(hs.size()); ++i) {
    dds_builtintopic_endpoint_t* ep = dds_get_matched_subscription_data(writer, hs[static_cast<std::size_t>(i)]);
    if (!ep) continue;
    const bool same = std::memcmp(ep->participant_key.v, pp.data(), pp.size()) == 0;
    dds_builtintopic_free_endpoint(ep);
    if (same) return true;
  }
  return false;
}

/// Live faults (swarm fault) in, replies out; process orders out to the launchers.
class FaultDesk {
 public:
  FaultDesk(dds_entity_t pp, int robots, int first_index, const std::string& mark)
      : robots_(robots),
        index_(first_index),
        t_fault_(wire::make_topic(pp, TopicKind::kFault)),
        t_reply_(wire::make_topic(pp, TopicKind::kFaultReply)),
        t_order_(wire::make_topic(pp, TopicKind::kProcess)),
        reader_(wire::make_reader(pp, t_fault_.get(), TopicKind::kFault, "")),
        reply_(wire::make_writer(pp, t_reply_.get(), TopicKind::kFaultReply, "", mark)),
        orders_(wire::make_writer(pp, t_order_.get(), TopicKind::kProcess, "", mark)) {}

  dds_entity_t reader() const { return reader_.get(); }
  /// Launchers listening for process orders.
  std::uint32_t launchers() const { return wire::matched_readers(orders_.get()); }

  /// Reads live fault commands: each well-formed one is scheduled from the
  /// current step on (or its own later `at`), each bad one rejected with its
  /// one-line reason. Both are answered and recorded; the run goes on.
  void take(World& world) {
    wire::take_each<swarm_wire_FaultCommand>(reader_.get(), 16, [&](const swarm_wire_FaultCommand& c,
                                                                     const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      swarm_wire_FaultReply r{};
      r.seq = c.seq;
      std::string message, id;
      const std::string text = c.fault_yaml ? c.fault_yaml : "";
      try {
        const YAML::Node n = scenario::parse_yaml(text, "swarm fault", "fault");
        scenario::Fault f = scenario::parse_fault(n, "swarm fault", "fault", robots_, index_, true);
        if (f.at >= 0 && f.at < world.step()) {
          throw scenario::ScenarioError("swarm fault: key 'fault.at': value '" + std::to_string(f.at) +
                                        "': that step has passed (the run is at step " + std::to_string(world.step()) + ")");
        }
        ++index_;
        // "Now" is the next step: this one may be under way.
        if (f.at < 0 || f.at == world.step()) f.at = world.step() + 1;
        r.accepted = true;
        r.at = f.at;
        id = f.id;
        message = "scheduled";
        world.add_event(Event{world.step(), "fault_received", -1, "id=" + f.id + " " + f.yaml});
        world.schedule(std::move(f));
      } catch (const std::exception& e) {
        // A command that is not a fault, whatever it holds, is rejected: the world never dies of a message.
        r.accepted = false;
        r.at = world.step();
        message = e.what();
        world.add_event(Event{world.step(), "fault_rejected", -1, message});
      }
      r.id = const_cast<char*>(id.c_str());
      r.message = const_cast<char*>(message.c_str());
      wire::write(reply_.get(), r);
    });
  }

  void order(const ProcessOrder& o, std::int64_t step) {
    swarm_wire_ProcessOrder m{};
    m.robot = o.robot;
    m.action = static_cast<uint8_t>(o.action);
    m.step = step;
    wire::write(orders_.get(), m);
  }

 private:
  int robots_;
  int index_;
  Entity t_fault_, t_reply_, t_order_;
  Entity reader_, reply_, orders_;
};

/// Owns the wire-side storage of one frame while it is written.
void write_frame(dds_entity_t writer, const Frame& f, bool answer, bool stop) {
  std::vector<swarm_wire_Delivery> ds(f.deliveries.size());
  std::vector<std::vector<int32_t>> ids(f.deliveries.size());
  std::vector<std::vector<float>> tfs(f.deliveries.size());
  for (std::size_t k = 0; k < f.deliveries.size(); ++k) {
    const auto& d = f.deliveries[k];
    ds[k].step = d.step;
    ds[k].payload.sender = d.payload.sender;
    ds[k].payload.round = d.payload.round;
    ds[k].payload.flags = d.payload.flags;
    ds[k].payload.sent_ns = d.payload.sent_ns;
    ids[k].assign(d.payload.neighbours.begin(), d.payload.neighbours.end());
    wire::borrow(ds[k].payload.neighbours, ids[k]);
    tfs[k] = d.payload.tfs;
    wire::borrow(ds[k].payload.tfs, tfs[k]);
  }
  swarm_wire_SensorFrame m{};
  m.robot = f.robot;
  m.step = f.step;
  m.ir_left = f.ir.front_left;
  m.ir_right = f.ir.front_right;
  m.ir_back = f.ir.back;
  m.lit = f.lit;
  m.odometry_left = f.odometry_left;
  m.odometry_right = f.odometry_right;
  m.answer = answer;
  m.stop = stop;
  wire::borrow(m.deliveries, ds);
  wire::write(writer, m);
}

void write_snapshot(dds_entity_t writer, const World& world, const std::vector<Event>& events, bool final,
                    double startup_s, double wall_s, std::uint64_t dropped) {
  const auto truth = world.truth();
  std::vector<swarm_wire_RobotTruth> rs(truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const auto& t = truth[i];
    auto& r = rs[i];
    r.robot = t.robot;
    r.x = t.pose.position.x();
    r.y = t.pose.position.y();
    r.theta = t.pose.theta;
    r.alive = t.alive;
    r.motion = static_cast<uint8_t>(t.motion);
    r.state = t.status.state;
    r.red = t.status.red;
    r.group = t.status.group;
    r.degree = static_cast<int16_t>(t.status.degree);
    r.insider = t.status.insider;
    r.outsider = t.status.outsider;
    r.beta = static_cast<float>(t.status.beta);
    r.steps_forward = t.steps[0];
    r.steps_turn = t.steps[1];
    r.steps_reverse = t.steps[2];
    r.steps_stop = t.steps[3];
  }
  std::vector<swarm_wire_RunEvent> es(events.size());
  for (std::size_t k = 0; k < events.size(); ++k) {
    es[k].step = events[k].step;
    es[k].kind = const_cast<char*>(events[k].kind.c_str());
    es[k].robot = events[k].robot;
    es[k].detail = const_cast<char*>(events[k].detail.c_str());
  }
  swarm_wire_WorldSnapshot m{};
  m.step = world.step();
  m.final = final;
  m.startup_s = startup_s;
  m.wall_s = wall_s;
  m.dropped_messages = dropped;
  m.wakes = world.wakes();
  wire::borrow(m.robots, rs);
  wire::borrow(m.events, es);
  wire::write(writer, m);
}

class Progress {
 public:
  explicit Progress(std::string dir) : path_(std::move(dir) + "/progress") {}
  void maybe_write(std::int64_t step, std::int64_t steps, int alive, bool force = false) {
    const auto now = Clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    const std::string tmp = path_ + ".tmp";
    {
      std::ofstream out(tmp);
      out << step << ' ' << steps << ' ' << alive << '\n';
    }
    std::rename(tmp.c_str(), path_.c_str());
  }

 private:
  std::string path_;
  Clock::time_point last_{};
};

}  // namespace

int run_world(const scenario::Scenario& s, const NodeOptions& opt, const std::atomic<bool>& stop) {
  World world(s);
  const int n = world.size();

  // Shard k of the agents (robots k*S .. (k+1)*S-1) lives on DDS domain
  // domain + k: discovery is quadratic within a domain (every agent learns of
  // every frame writer), so shards keep it to S^2 per shard. Shard 0 shares the
  // world's own domain with the monitor.
  const int shard_size = std::max(1, opt.shard_size);
  const int shards = (n + shard_size - 1) / shard_size;
  struct Shard {
    Entity pp;
    Entity t_cmd, t_frame, t_hello;
    Entity cmd_reader, hello_reader;
  };
  std::vector<Shard> shard(static_cast<std::size_t>(std::max(1, shards)));
  for (std::size_t k = 0; k < shard.size(); ++k) {
    auto& sh = shard[k];
    sh.pp = wire::make_participant(static_cast<dds_domainid_t>(opt.domain + static_cast<int>(k)), opt.lease_s);
    sh.t_cmd = wire::make_topic(sh.pp.get(), TopicKind::kCommand);
    sh.t_frame = wire::make_topic(sh.pp.get(), TopicKind::kFrame);
    sh.t_hello = wire::make_topic(sh.pp.get(), TopicKind::kHello);
    sh.cmd_reader = wire::make_reader(sh.pp.get(), sh.t_cmd.get(), TopicKind::kCommand, "");
    sh.hello_reader = wire::make_reader(sh.pp.get(), sh.t_hello.get(), TopicKind::kHello, "r*");
  }
  const dds_entity_t pp0 = shard[0].pp.get();
  Entity t_snap = wire::make_topic(pp0, TopicKind::kSnapshot);
  // Writers only the world may have carry the run's mark, so that readers can
  // tell them from a stray writer of the same topic.
  const std::string mark = wire::world_mark(wire::run_id_from_env());
  Entity snap_writer = wire::make_writer(pp0, t_snap.get(), TopicKind::kSnapshot, "", mark);
  ViewStream view(pp0, t_snap.get(), s.view_pose_interval, mark);  // swarm view's poses, only while one listens
  // A partition per robot: a frame crosses the wire only to the one agent that reads it.
  std::vector<Entity> frame_writers;
  frame_writers.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto& sh = shard[static_cast<std::size_t>(i / shard_size)];
    frame_writers.push_back(wire::make_writer(sh.pp.get(), sh.t_frame.get(), TopicKind::kFrame, wire::robot_partition(i), mark));
  }

  FaultDesk desk(pp0, n, static_cast<int>(s.faults.size()), mark);

  // One waitset over every shard's readers (a waitset owned by the library may
  // hold conditions of several domains).
  Entity waitset(dds_create_waitset(DDS_CYCLONEDDS_HANDLE), "dds_create_waitset");
  std::vector<dds_entity_t> hello_readers, cmd_readers;
  for (auto& sh : shard) {
    hello_readers.push_back(sh.hello_reader.get());
    cmd_readers.push_back(sh.cmd_reader.get());
    for (dds_entity_t r : {sh.cmd_reader.get(), sh.hello_reader.get()}) {
      const dds_entity_t cond = wire::check(dds_create_readcondition(r, DDS_ANY_STATE), "readcondition");
      wire::check(dds_waitset_attach(waitset.get(), cond, 0), "dds_waitset_attach");
    }
  }
  {
    const dds_entity_t cond = wire::check(dds_create_readcondition(desk.reader(), DDS_ANY_STATE), "readcondition");
    wire::check(dds_waitset_attach(waitset.get(), cond, 0), "dds_waitset_attach");
  }
  auto wait_for = [&](dds_duration_t timeout) {
    dds_attach_t xs[1];
    wire::check(dds_waitset_wait(waitset.get(), xs, 1, timeout), "dds_waitset_wait");
  };

  Agents agents(n, shard_size, hello_readers, cmd_readers);
  // dropped: harmless leftovers (a late duplicate answer under load);
  // rejected, by topic: messages that claim what is not theirs or are malformed.
  std::uint64_t dropped = 0;
  std::map<std::string, std::uint64_t> rejected;
  int drop_events = 0;
  auto drop = [&](const std::string& why) {
    ++dropped;
    // The first few are worth a row each; past that the count tells the story.
    if (drop_events < 20) {
      world.add_event(Event{world.step(), "message_dropped", -1, why});
      ++drop_events;
    }
  };
  auto rejector = [&](const char* topic) {
    return [&, topic](const std::string& why) {
      ++rejected[topic];
      if (drop_events < 20) {
        world.add_event(Event{world.step(), "message_rejected", -1, std::string(topic) + ": " + why});
        ++drop_events;
      }
    };
  };
  const auto reject_hello = rejector("swarm_hello");
  const auto reject_command = rejector("swarm_command");
  bool started = false;
  // False once the world decided something on the wall clock (a robot lost, hung
  // or given up): the record is then no longer a function of the seed alone.
  bool seed_determined = s.mode == scenario::Mode::kLockstep;
  // Robots whose lease lapsed while their process (on this host) still runs.
  std::set<int> lapsed;
  // Lockstep: the frame each waiting robot was sent, to send again after a lapse.
  std::vector<std::optional<Frame>> last_frame(static_cast<std::size_t>(n));
  // Robots thawed after a freeze, and when: their lease may lapse while the
  // process comes back, wherever it runs.
  std::map<int, Clock::time_point> thawed_at;
  auto excused = [&](int robot) {
    if (world.frozen(robot)) return true;
    auto it = thawed_at.find(robot);
    return it != thawed_at.end() && Clock::now() - it->second < std::chrono::seconds(30);
  };
  auto lost = [&](int robot) {
    // Before the first step a lost lease only means "not ready yet".
    if (!started || !world.alive(robot)) return;
    if (s.mode == scenario::Mode::kRealtime && !excused(robot) && agents.local_process_alive(robot)) {
      // Realtime: a robot silent for longer than its lease is not counted alive,
      // whatever stopped it; if the same process comes back, so does the robot.
      world.kill(robot, "silent for longer than its lease (its process still runs)");
      seed_determined = false;
      return;
    }
    if (excused(robot) || agents.local_process_alive(robot)) {
      // Lockstep: a starved host let the lease lapse: wait for the process, do not kill the robot.
      if (lapsed.insert(robot).second) world.add_event(Event{world.step(), "lease_lapsed", robot, "process still runs"});
      return;
    }
    world.kill(robot, "agent process lost");
    seed_determined = false;
  };
  auto back = [&](int robot, const std::string& detail) {
    if (!started) return;
    if (lapsed.erase(robot)) {
      // Anything written while it was unmatched is lost: send its frame again.
      const auto& f = last_frame[static_cast<std::size_t>(robot)];
      if (s.mode == scenario::Mode::kLockstep && f && world.alive(robot)) {
        write_frame(frame_writers[static_cast<std::size_t>(robot)].get(), *f, true, false);
      }
      return;
    }
    if (!world.alive(robot)) world.revive(robot, detail);
  };
  // A lapsed robot whose process is gone after all is dead.
  auto check_lapsed = [&] {
    for (auto it = lapsed.begin(); it != lapsed.end();) {
      if (excused(*it) || agents.local_process_alive(*it)) {
        ++it;
        continue;
      }
      world.kill(*it, "agent process lost");
      seed_determined = false;
      it = lapsed.erase(it);
    }
  };
  Progress progress(opt.run_dir);

  // Restarted robots: a fresh process said hello; it is revived once the
  // world's frame writer reaches its reader. Lockstep waits for them (so the
  // record stays a function of the seed); a restart that never comes is given up.
  // restart_asked: restarts not yet back nor given up, and when they were asked.
  std::map<int, Clock::time_point> restart_asked;
  std::map<int, long> restart_from_pid;  // the process a restart replaces
  std::set<int> rejoining;
  constexpr auto kRestartTimeout = std::chrono::seconds(60);
  // Agent exits the launchers report (dds/agent_exits.hpp): a fresh process that
  // dies before the world takes it back is a failed restart, given up at once.
  wire::AgentExitReader exits(opt.run_dir);
  auto check_rejoined = [&] {
    for (const auto& e : exits.take()) {
      if (!restart_asked.count(e.robot) || e.pid == restart_from_pid[e.robot]) continue;
      world.add_event(Event{world.step(), "restart_failed", e.robot,
                            "the fresh process (pid " + std::to_string(e.pid) + ") exited with code " +
                                std::to_string(e.code) + " before it was back"});
      restart_asked.erase(e.robot);
      rejoining.erase(e.robot);
      seed_determined = false;
    }
    for (int r : agents.take_rejoined()) rejoining.insert(r);
    for (auto it = rejoining.begin(); it != rejoining.end();) {
      const auto& w = frame_writers[static_cast<std::size_t>(*it)];
      if (!writer_reaches(w.get(), agents.participant(*it))) {
        ++it;
        continue;
      }
      lapsed.erase(*it);
      restart_asked.erase(*it);
      world.revive(*it, "restarted");
      it = rejoining.erase(it);
    }
    for (auto it = restart_asked.begin(); it != restart_asked.end();) {
      if (!world.awaiting_restart(it->first)) {
        it = restart_asked.erase(it);
      } else if (Clock::now() - it->second > kRestartTimeout) {
        world.add_event(Event{world.step(), "restart_failed", it->first, "no fresh process within 60 s"});
        seed_determined = false;
        it = restart_asked.erase(it);
      } else {
        ++it;
      }
    }
  };
  // Starts and ends the faults due at this step; process faults go out as orders.
  auto begin_step = [&] {
    for (const auto& o : world.begin_step()) {
      desk.order(o, world.step());
      if (o.action == ProcessOrder::Action::kCont) thawed_at[o.robot] = Clock::now();
      if (o.action == ProcessOrder::Action::kRestart) {
        restart_asked[o.robot] = Clock::now();
        restart_from_pid[o.robot] = agents.pid(o.robot);
      }
    }
  };

  // --- Start-up: every agent has said hello and reads its frames; the monitor listens.
  // An agent whose process exited (its launcher says so) or that is not ready by
  // the start-up timeout is a robot failure like any other: robot_lost at step 0,
  // and the run starts without it.
  const auto t_start = Clock::now();
  std::vector<char> given_up(static_cast<std::size_t>(n), 0);
  int given_up_count = 0;
  auto give_up = [&](int robot, const std::string& why) {
    given_up[static_cast<std::size_t>(robot)] = 1;
    ++given_up_count;
    world.kill(robot, why);
    seed_determined = false;
  };
  for (;;) {
    agents.poll(world, lost, back, reject_hello);
    for (const auto& e : exits.take()) {
      // A report about a process that is not the one that said hello is stale.
      if (e.robot < 0 || e.robot >= n || given_up[static_cast<std::size_t>(e.robot)]) continue;
      if (agents.pid(e.robot) != 0 && agents.pid(e.robot) != e.pid) continue;
      give_up(e.robot, "agent process (pid " + std::to_string(e.pid) + ") exited with code " + std::to_string(e.code) +
                           " before the run started");
    }
    // The launchers too (at least one), so that process faults reach them.
    const bool others = wire::matched_readers(snap_writer.get()) > 0 && desk.launchers() > 0;
    std::vector<int> missing;
    for (int i = 0; i < n; ++i) {
      if (given_up[static_cast<std::size_t>(i)]) continue;
      if (!agents.live(i) || wire::matched_readers(frame_writers[static_cast<std::size_t>(i)].get()) == 0) missing.push_back(i);
    }
    if (given_up_count == n) {
      spdlog::error("world_server: every agent exited before the run started (see agents.log)");
      return 3;
    }
    if (others && missing.empty()) break;
    if (stop) return 0;
    if (Clock::now() - t_start > std::chrono::duration<double>(opt.startup_timeout_s)) {
      if (!others || static_cast<int>(missing.size()) + given_up_count == n) {
        spdlog::error("world_server: start-up timed out after {} s: {} of {} agents joined, monitor {}, launchers {}",
                      opt.startup_timeout_s, agents.present(), n,
                      wire::matched_readers(snap_writer.get()) > 0 ? "present" : "absent", desk.launchers());
        return 3;
      }
      for (int i : missing) {
        give_up(i, fmt::format("not ready within the start-up timeout of {:g} s", opt.startup_timeout_s));
        desk.order(ProcessOrder{i, ProcessOrder::Action::kKill}, 0);  // it must not join later
      }
      break;
    }
    wait_for(DDS_MSECS(50));
  }
  started = true;
  const double cpu_at_start = process_cpu_s();
  const double startup_s = opt.launch_epoch_s > 0 ? epoch_now() - opt.launch_epoch_s : 0.0;
  const auto t0 = Clock::now();
  auto wall = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  world.add_event(run_started_event(s, n));
  spdlog::info("world_server: {} of {} agents joined, start-up {:.2f} s", n - given_up_count, n, startup_s);

  const bool lockstep = s.mode == scenario::Mode::kLockstep;
  const double period_s = s.step_ms / 1000.0 / s.time_scale;
  std::vector<std::optional<Command>> answered(static_cast<std::size_t>(n));
  std::vector<char> waiting(static_cast<std::size_t>(n), 0);
  bool interrupted = false;
  // Lockstep: an agent that has not answered within answer_timeout wall seconds
  // and is not excused (frozen on purpose, or just thawed) is hung: robot_hung,
  // its process killed by order, and the run goes on without it. A lapsed lease
  // of a live process is waited for as before, but no longer than this.
  auto give_up_hung = [&](const std::vector<int>& due, Clock::time_point asked) {
    if (Clock::now() - asked < std::chrono::duration<double>(s.answer_timeout)) return;
    for (int i : due) {
      if (!waiting[static_cast<std::size_t>(i)] || !world.alive(i) || excused(i)) continue;
      world.add_event(
          Event{world.step(), "robot_hung", i, fmt::format("no answer within answer_timeout {:g} s", s.answer_timeout)});
      desk.order(ProcessOrder{i, ProcessOrder::Action::kKill}, world.step());
      lapsed.erase(i);
      world.kill(i, "hung");
      seed_determined = false;
    }
  };
  std::function<void(std::size_t)> take_shard_commands;
  std::vector<int> reached;  // realtime: receivers of broadcasts not yet handed over
  // Realtime: a frame at least this often keeps each agent's clock anchored.
  const std::int64_t heartbeat = opt.defer_deliveries ? 5 * s.cadence : s.cadence;

  auto take_commands = [&] {
    for (std::size_t k = 0; k < agents.shards(); ++k) take_shard_commands(k);
  };
  take_shard_commands = [&](std::size_t k) {
    wire::take_each<swarm_wire_MotionCommand>(agents.command_reader(k), 256, [&](const swarm_wire_MotionCommand& m, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      Command c = command_from_wire(m);
      if (!agents.owns(k, c.robot, info.publication_handle)) {
        reject_command("command claims robot " + std::to_string(c.robot) + " from another process or outside the run");
        return;
      }
      if (auto why = world.validate(c); !why.empty()) {
        reject_command("malformed command from robot " + std::to_string(c.robot) + ": " + why);
        return;
      }
      if (!world.alive(c.robot)) return;
      if (lockstep) {
        const auto r = static_cast<std::size_t>(c.robot);
        if (!waiting[r] || c.step != world.step() || c.hold_until <= c.step) {
          drop("unexpected command from robot " + std::to_string(c.robot) + " for step " + std::to_string(c.step));
          return;
        }
        answered[r] = std::move(c);
        waiting[r] = 0;
      } else {
        for (int j : world.apply(c)) reached.push_back(j);
      }
    });
  };
  // Realtime, between two ticks: hand deliveries over as soon as the medium has them.
  auto deliver_now = [&] {
    std::sort(reached.begin(), reached.end());
    reached.erase(std::unique(reached.begin(), reached.end()), reached.end());
    std::uint64_t woken = 0;
    for (int j : reached) {
      if (world.has_pending(j) && world.needs_frame(j, heartbeat, opt.defer_deliveries)) {
        write_frame(frame_writers[static_cast<std::size_t>(j)].get(), world.take_frame(j), false, false);
        ++woken;
      }
    }
    world.count_wake(woken);
    reached.clear();
  };

  std::int64_t next_poll = 0;
  auto tick = t0;
  while (world.step() < s.steps) {
    if (stop) {
      interrupted = true;
      break;
    }
    const std::int64_t step = world.step();
    if (lockstep) {
      if (step >= next_poll) {
        agents.poll(world, lost, back, reject_hello);
        desk.take(world);
        next_poll = step + 100;
        check_lapsed();
      }
      begin_step();
      // A restarted robot rejoins at the step it was restarted at.
      while (!stop && !restart_asked.empty()) {
        agents.poll(world, lost, back, reject_hello);
        check_rejoined();
        if (!restart_asked.empty()) wait_for(DDS_MSECS(20));
      }
      std::vector<int> due;
      for (auto& f : due_frames(world)) {
        const auto i = static_cast<std::size_t>(f.robot);
        due.push_back(f.robot);
        write_frame(frame_writers[i].get(), f, true, false);
        last_frame[i] = std::move(f);
        waiting[i] = 1;
      }
      const auto asked_at = Clock::now();
      while (!stop) {
        take_commands();
        std::size_t outstanding = 0;
        for (int i : due) {
          if (waiting[static_cast<std::size_t>(i)] && world.alive(i)) ++outstanding;
        }
        if (outstanding == 0) break;
        wait_for(DDS_MSECS(100));
        agents.poll(world, lost, back, reject_hello);
        desk.take(world);
        check_lapsed();
        give_up_hung(due, asked_at);
      }
      apply_answers(world, due, answered);
      for (int i : due) waiting[static_cast<std::size_t>(i)] = 0;
      if (stop) continue;
    } else {
      desk.take(world);
      begin_step();
      take_commands();
      if (step >= next_poll) {
        agents.poll(world, lost, back, reject_hello);
        check_rejoined();
        next_poll = step + 10;
        check_lapsed();
      }
      std::uint64_t woken = 0;
      for (int i = 0; i < n; ++i) {
        if (world.needs_frame(i, heartbeat, opt.defer_deliveries)) {
          write_frame(frame_writers[static_cast<std::size_t>(i)].get(), world.take_frame(i), false, false);
          ++woken;
        }
      }
      world.count_wake(woken);
    }
    if (snapshot_due(s, step)) write_snapshot(snap_writer.get(), world, world.drain_events(), false, startup_s, wall(), dropped);
    view.maybe_publish(step, world);
    progress.maybe_write(step, s.steps, world.alive_count());
    world.advance();
    if (!lockstep) {
      reached.clear();  // this step's frames went out above
      tick += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
      // Deferred deliveries go out at the ticks only: commands taken then take
      // effect at the same step as commands served the moment they arrive, and
      // the world is not woken once per command (at 1,000 agents, ~2,000 times
      // a second, with a context switch each).
      if (opt.defer_deliveries) {
        std::this_thread::sleep_until(tick);
        continue;
      }
      // Immediate deliveries: until the next tick, serve commands as they come.
      for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(tick - Clock::now()).count();
        if (left <= 0 || stop) break;
        wait_for(static_cast<dds_duration_t>(left));
        take_commands();
        deliver_now();
      }
    }
  }

  world.add_event(run_ended_event(world.step(), interrupted, dropped));
  write_snapshot(snap_writer.get(), world, world.drain_events(), true, startup_s, wall(), dropped);
  progress.maybe_write(world.step(), s.steps, world.alive_count(), true);
  for (int i = 0; i < n; ++i) {
    if (world.alive(i)) write_frame(frame_writers[static_cast<std::size_t>(i)].get(), world.take_frame(i), false, true);
  }
  {
    // The world's own account of the stepping phase, for the launcher's summary.
    const double w = wall();
    const double cpu = process_cpu_s() - cpu_at_start;
    std::ofstream out(opt.run_dir + "/world_stats.json");
    out << "{\"steps\": " << world.step() << ", \"stepping_wall_s\": " << w << ", \"stepping_cpu_s\": " << cpu
        << ", \"cpu_share\": " << (w > 0 ? cpu / w : 0.0) << ", \"agent_wakes\": " << world.wakes()
        << ", \"rejected_messages\": {";
    const char* sep = "";
    for (const auto& [topic, count] : rejected) {
      out << sep << '"' << topic << "\": " << count;
      sep = ", ";
    }
    out << "}, \"seed_determined\": " << (seed_determined && !interrupted ? "true" : "false") << "}\n";
  }
  dds_wait_for_acks(snap_writer.get(), DDS_SECS(10));
  spdlog::info("world_server: {} at step {} after {:.2f} s wall", interrupted ? "interrupted" : "completed",
               world.step(), wall());
  return 0;
}

}  // namespace swarm::world
