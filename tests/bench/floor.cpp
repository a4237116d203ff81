// swarm_floor: the floor under `swarm run --mode lockstep` (issue "the floor").
// It steps the same World core and the same Controllers in one process, without
// DDS, through the world's own protocol core (world::Stepper::on, as
// world_server/dds/world_node.cpp drives it) and the agent edge's answers
// (robot_agent/dds/agent_node.cpp), and records the snapshots
// with the same monitor core, so that its poses.csv and metrics.csv are
// byte-identical to those of a real lockstep run of the same scenario and seed.
// Its wall time is what a run would cost with no processes and no middleware.
//
//   swarm_floor [SCENARIO.yaml] [--robots N] [--steps T] [--seed S] [--set k=v ...] --out DIR
//
// DIR gets scenario.yaml, metrics.csv, poses.csv, events.csv (without the
// process rows: agent_joined, lease_lapsed), run.sqlite, monitor.state,
// summary.json (the monitor's, with status, wall_s and "engine": "inprocess")
// and floor.json (wall_s, stepping_wall_s, monitor_s: the part of it spent
// recording, steps, robots). `swarm sweep --engine inprocess` runs it per run.
#include <CLI/CLI.hpp>
#include <common/cli.hpp>
#include <common/run_folder.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "monitor/core/intake.hpp"
#include "monitor/core/recording.hpp"
#include "robot_agent/core/answer.hpp"
#include "robot_agent/core/controller.hpp"
#include "scenario/scenario.hpp"
#include "world_server/core/stepper.hpp"
#include "world_server/core/world.hpp"

namespace {

using namespace swarm;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// ------------------------------------------------ what crosses the wire, in process

/// A frame as the agent's edge turns it into an observation (world_node's
/// write_frame, then agent_node's observation_from).
agent::Observation observation_of(const world::Frame& f) {
  agent::Observation o;
  o.step = f.step;
  o.ir_left = f.ir.front_left;
  o.ir_right = f.ir.front_right;
  o.ir_back = f.ir.back;
  o.lit = f.lit;
  o.heard.reserve(f.deliveries.size());
  for (const auto& d : f.deliveries) {
    o.heard.push_back(
        agent::Message{d.payload.sender, d.payload.round, d.payload.flags, d.payload.neighbours, d.payload.tfs, d.step});
  }
  return o;
}

/// An answer as the world's edge reads it (world_node's command_from_wire).
world::Command command_of(const agent::Answer& a) {
  world::Command c;
  c.robot = a.robot;
  c.step = a.step;
  c.left = a.left;
  c.right = a.right;
  c.motion = static_cast<world::Motion>(a.motion);
  c.hold_until = a.hold_until;
  c.wake_mask = a.wake_mask;
  c.status = world::RobotStatus{a.state, a.red, a.group, a.degree, a.insider, a.outsider, a.beta};
  if (a.broadcast) {
    const auto& m = *a.broadcast;
    c.broadcast = world::Payload{m.sender, m.round, m.flags, m.neighbours, m.tfs, 0};
  }
  return c;
}

/// A robot of a snapshot as the monitor's edge reads it (beta travels as a float).
monitor::RobotSample sample_of(const world::RobotTruth& t) {
  monitor::RobotSample r;
  r.robot = t.robot;
  r.position = {t.pose.position.x(), t.pose.position.y()};
  r.theta = t.pose.theta;
  r.alive = t.alive;
  r.motion = static_cast<int>(t.motion);
  r.state = t.status.state;
  r.red = t.status.red;
  r.group = t.status.group;
  r.degree = static_cast<std::int16_t>(t.status.degree);
  r.insider = t.status.insider;
  r.outsider = t.status.outsider;
  r.beta = static_cast<float>(t.status.beta);
  for (int k = 0; k < 4; ++k) r.steps[k] = t.steps[k];
  r.heard = t.heard;
  return r;
}

/// A snapshot of the world with the events since the last one, without the rows
/// only real processes have (agent_joined: their PIDs).
monitor::Snapshot snapshot_of(const world::World& w, std::vector<world::Event> events, bool final, double wall_s) {
  monitor::Snapshot snap;
  snap.step = w.step();
  snap.final = final;
  snap.wall_s = wall_s;
  snap.wakes = w.wakes();
  for (const auto& t : w.truth()) snap.robots.push_back(sample_of(t));
  for (auto& e : events) {
    if (e.kind != "agent_joined") snap.events.push_back({e.step, std::move(e.kind), e.robot, std::move(e.detail)});
  }
  return snap;
}

// ------------------------------------------------ the three roles

/// The agents: one Controller per robot, as each agent process holds it.
class Agents {
 public:
  explicit Agents(const scenario::Scenario& s) : s_(s), params_(agent::ControllerParams::from(s)) {
    controllers_.reserve(static_cast<std::size_t>(s.robots));
    for (int i = 0; i < s.robots; ++i) controllers_.push_back(fresh(i));
  }

  /// A restarted robot: a fresh process, a fresh controller.
  void restart(int i) { controllers_[static_cast<std::size_t>(i)] = fresh(i); }

  /// The agent's lockstep answer to its frame.
  world::Command answer(const world::Frame& f) {
    auto& c = controllers_[static_cast<std::size_t>(f.robot)];
    const agent::Decision d = c.step(observation_of(f));
    return command_of(agent::answer_for(f.robot, f.step, d, c.status()));
  }

 private:
  agent::Controller fresh(int i) const {
    return agent::Controller(i, params_, scenario::derive_seed(s_.seed, scenario::kController, static_cast<std::uint64_t>(i)));
  }

  const scenario::Scenario& s_;
  agent::ControllerParams params_;
  std::vector<agent::Controller> controllers_;
};

/// The monitor: the record of the run folder, fed snapshot by snapshot, by the
/// monitor process's own recording rules (monitor/core/recording.hpp).
class Monitor {
 public:
  Monitor(const scenario::Scenario& s, const std::string& dir) : rec_(s, monitor::Recording::Options{dir}) {}
  void record(const monitor::Snapshot& snap) {
    const auto t = Clock::now();
    rec_.on_snapshot(snap, 0.0);
    seconds_ += seconds_since(t);
  }
  /// Wall time spent recording (what a real run's monitor process does beside the world).
  double seconds() const { return seconds_; }
  /// summary.json's text as the monitor writes it, before the launcher adds its facts.
  std::string summary() const { return rec_.summary(0); }
  std::string status() const { return rec_.status(false); }

 private:
  monitor::Recording rec_;
  double seconds_ = 0.0;
};

struct Timing {
  double stepping_s = 0.0;  ///< the whole loop, recording included
  double monitor_s = 0.0;   ///< of which recording the snapshots
  std::string summary;      ///< the monitor's summary.json text
  std::string status;       ///< completed (or what the monitor's rules say)
};

/// The agents' side of the protocol in process: robot i's process number k
/// (0, then one more per restart) has its own participant and PID.
struct Processes {
  std::vector<int> generation;
  world::ParticipantId participant(int i) const {
    world::ParticipantId p{};
    const int k = generation[static_cast<std::size_t>(i)];
    for (int b = 0; b < 4; ++b) p[static_cast<std::size_t>(b)] = static_cast<unsigned char>(i >> (8 * b));
    for (int b = 0; b < 4; ++b) p[static_cast<std::size_t>(4 + b)] = static_cast<unsigned char>(k >> (8 * b));
    return p;
  }
  world::Hello hello(int i) const {
    world::Hello h{i, 1 + i + generation[static_cast<std::size_t>(i)] * static_cast<long>(generation.size()), "floor",
                   participant(i), "r"};
    h.partition += std::to_string(i);
    return h;
  }
};

/// The lockstep run: world_node.cpp's loop around Stepper::on, every agent
/// answering its frame at once, a restarted robot's fresh process back at once.
Timing run(const scenario::Scenario& s, const std::string& dir) {
  using Next = world::Actions::Next;
  world::World w(s);
  Agents agents(s);
  Monitor mon(s, dir);
  world::Stepper core(w, s, w.size(), world::StepperOptions{"floor", {}, true, 1e9, 30.0, 1e9}, 0.0);
  Processes procs{std::vector<int>(static_cast<std::size_t>(w.size()), 0)};
  for (int i = 0; i < w.size(); ++i) core.on(world::input::HelloRead{0, procs.hello(i)}, 0.0);
  const auto t0 = Clock::now();
  core.startup(0.0, std::vector<char>(static_cast<std::size_t>(w.size()), 1), world::Peers{true, 1});
  std::vector<int> restarting;
  for (;;) {
    world::Actions a = core.on(world::input::Tick{}, 0.0);
    for (const auto& o : a.orders) {
      if (o.action != world::ProcessOrder::Action::kRestart) continue;  // kill, stop, cont: the world has done it
      agents.restart(o.robot);
      restarting.push_back(o.robot);
    }
    for (int i : a.woken) {
      core.on(world::input::CommandRead{0, agents.answer(core.frame(i)), [&procs, i] { return procs.participant(i); }},
              0.0);
    }
    if (a.snapshot) mon.record(snapshot_of(w, std::move(*a.snapshot), false, seconds_since(t0)));
    if (a.next == Next::kOver) break;
    if (a.next == Next::kRejoin) {
      for (int r : restarting) {
        ++procs.generation[static_cast<std::size_t>(r)];
        core.on(world::input::HelloRead{0, procs.hello(r)}, 0.0);
      }
      restarting.clear();
    }
    for (int r : a.reach) core.on(world::input::Reached{r}, 0.0);
  }
  core.end(false);
  mon.record(snapshot_of(w, core.take_events(), true, seconds_since(t0)));
  return {seconds_since(t0), mon.seconds(), mon.summary(), mon.status()};
}

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

}  // namespace

int main(int argc, char** argv) {
  const auto t_launch = Clock::now();
  CLI::App app{"swarm_floor: a lockstep run in one process, without DDS (the floor under swarm run)"};
  std::string scenario_path, out;
  std::optional<int> robots;
  std::optional<long long> steps, seed;
  std::vector<std::string> sets;
  app.add_option("scenario", scenario_path, "scenario YAML file (defaults when absent)");
  app.add_option("--robots", robots, "number of robots");
  app.add_option("--steps", steps, "number of steps");
  app.add_option("--seed", seed, "random seed");
  app.add_option("--set", sets, "set a scenario key: key=value (value read as YAML); repeatable");
  app.add_option("--out", out, "run folder")->required();
  swarm::cli::add_version(app, "swarm_floor");
  if (const auto rc = swarm::cli::parse(app, argc, argv, "swarm_floor")) return *rc;  // bad arguments: one line, 2
  // As swarm run: the named options are --set shorthands, applied before the explicit ones.
  std::vector<std::string> overrides{"mode=lockstep"};
  if (robots) overrides.push_back("robots=" + std::to_string(*robots));
  if (steps) overrides.push_back("steps=" + std::to_string(*steps));
  if (seed) overrides.push_back("seed=" + std::to_string(*seed));
  overrides.insert(overrides.end(), sets.begin(), sets.end());
  scenario::Scenario s;
  try {
    const auto path = scenario_path.empty() ? std::nullopt : std::optional<std::string>(scenario_path);
    // The processes of a real run read the resolved scenario.yaml: so does the floor.
    const std::string yaml = scenario::to_yaml(scenario::load(path, overrides));
    s = scenario::load_text(yaml, "scenario.yaml");
    if (s.mode != scenario::Mode::kLockstep) throw scenario::ScenarioError("swarm_floor: key 'mode': only lockstep");
    if (s.agent_command != std::vector<std::string>{"robot_agent"}) {
      throw scenario::ScenarioError("swarm_floor: key 'agent_command': only robot_agent (the floor steps the built-in controller)");
    }
    std::filesystem::create_directories(out);
    write_text(run_folder::path(out, run_folder::File::kScenario), yaml);
  } catch (const scenario::ScenarioError& e) {
    std::cerr << "swarm_floor: " << e.what() << "\n";
    return 2;
  }
  try {
    const Timing t = run(s, out);
    const double wall = seconds_since(t_launch);
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "{\"wall_s\": %.3f, \"stepping_wall_s\": %.3f, \"monitor_s\": %.3f, \"steps\": %lld, \"robots\": %d}\n",
                  wall, t.stepping_s, t.monitor_s, static_cast<long long>(s.steps), s.robots);
    write_text(run_folder::path(out, run_folder::File::kFloor), buf);
    // summary.json: the monitor's, plus what the launcher would add that the floor
    // knows (swarm sweep --engine inprocess reads it as it reads a run's).
    auto j = nlohmann::json::parse(t.summary);
    j["status"] = t.status;
    j["wall_s"] = wall;
    j["engine"] = "inprocess";
    j["agent_processes"] = 0;
    j["seed_determined"] = true;  // one process, no wall clock in any decision
    run_folder::write_summary(out, j);
    std::printf("swarm_floor: %d robots x %lld steps: wall %.3f s (stepping %.3f s, of which recording %.3f s)\n", s.robots,
                static_cast<long long>(s.steps), wall, t.stepping_s, t.monitor_s);
  } catch (const std::exception& e) {
    std::cerr << "swarm_floor: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
