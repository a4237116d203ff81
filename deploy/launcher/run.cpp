// `swarm run`'s edge: sets the run up (run_setup.hpp), starts its children
// (launch.hpp), feeds their exits, the stop signals and the time to the
// supervision rules (supervisor.hpp) and carries out their orders, then merges
// and prints the summary (run_summary.hpp).
#include "launcher/run.hpp"
#include "common/run_folder.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <thread>

#include "common/exit_codes.hpp"
#include "common/provenance.hpp"
#include "common/vouch.hpp"
#include "dds/agent_exits.hpp"
#include "launcher/agents.hpp"
#include "launcher/export_mcap.hpp"
#include "launcher/fleet.hpp"
#include "launcher/launch.hpp"
#include "launcher/orders.hpp"
#include "process/children.hpp"
#include "launcher/run_setup.hpp"
#include "launcher/run_summary.hpp"
#include "launcher/supervisor.hpp"
#include "scenario/scenario.hpp"

namespace swarm::launcher {
namespace {

using Clock = std::chrono::steady_clock;

std::string self_dir() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

/// One run's children while they run, and what their supervision needs.
struct Live {
  Live(const RunPlan& p, const fs::path& d)
      : plan(p),
        dir(d),
        launcher_log(run_folder::path(d, run_folder::File::kLauncherLog).string()),
        fleet(kids, fleet_config(p)),
        sup({}, p.file(run_folder::File::kWorldLog), p.file(run_folder::File::kMonitorLog)) {}

  RunPlan plan;
  fs::path dir;
  std::string launcher_log;
  process::Children kids;
  AgentFleet fleet;
  // Process faults: the world orders, this launcher acts on the agents it started.
  std::optional<ProcessOrders> orders;
  Supervisor sup;
  pid_t world = 0, monitor = 0;
  double world_cpu_s = 0.0, monitor_cpu_s = 0.0, agents_cpu_s = 0.0;
  // This host's agents' CPU when the world had made its first step (its progress
  // file appeared) and when it had made its last (world_stats.json appeared), with
  // this launcher's time of each: start-up and stepping CPU per agent.
  std::optional<AgentCpu> agents_at_first_step, agents_at_last_step;
  Clock::time_point t_launch;

  double now_s() const { return std::chrono::duration<double>(Clock::now() - t_launch).count(); }
  pid_t pid_of(Child c) const { return c == Child::kWorld ? world : monitor; }
};

void carry_out(Live& r, const std::vector<Order>& orders) {
  for (const auto& o : orders) {
    switch (o.kind) {
      case Order::Kind::kAskToStop: r.kids.signal(r.pid_of(o.child), SIGTERM); break;
      case Order::Kind::kKill: r.kids.signal(r.pid_of(o.child), SIGKILL); break;
      case Order::Kind::kKillAll: r.kids.signal_all(SIGKILL); break;
      case Order::Kind::kRestartMonitor:
        try {
          r.monitor = start(r.kids, monitor_command(r.plan, true));
        } catch (const std::exception& ex) {
          carry_out(r, r.sup.on_monitor_restart_failed(ex.what(), r.now_s()));
        }
        break;
    }
  }
}

/// The agents' CPU seconds so far: those reaped (their rusage) and those alive (/proc).
double agents_cpu_now(const Live& r) {
  double cpu = r.agents_cpu_s;
  for (const pid_t p : r.fleet.pids()) {
    if (r.kids.running(p)) cpu += process::cpu_s_so_far(p);
  }
  // The fork server's own CPU (loading the libraries once, forking) is the agents' too.
  if (r.kids.running(r.fleet.server_pid())) cpu += process::cpu_s_so_far(r.fleet.server_pid());
  return cpu;
}

void sample_agents_cpu(Live& r) {
  if (r.fleet.pids().empty()) return;
  if (!r.agents_at_first_step && fs::exists(run_folder::path(r.dir, run_folder::File::kProgress))) {
    r.agents_at_first_step = AgentCpu{agents_cpu_now(r), r.now_s()};
  } else if (r.agents_at_first_step && !r.agents_at_last_step &&
             fs::exists(run_folder::path(r.dir, run_folder::File::kWorldStats))) {
    r.agents_at_last_step = AgentCpu{agents_cpu_now(r), r.now_s()};
  }
}

/// Hands every child that exited to the supervisor.
void reap(Live& r) {
  for (const auto& e : r.kids.reap()) {
    const double now = r.now_s();
    if (e.pid == r.world) {
      r.world_cpu_s = e.cpu_s;
      carry_out(r, r.sup.on_world_exit(e.code, now));
    } else if (e.pid == r.monitor) {
      r.monitor_cpu_s = e.cpu_s;
      carry_out(r, r.sup.on_monitor_exit(e.code, now));
    } else if (r.fleet.is_server(e.pid)) {
      // No robot: a robot started after this fails with a line that names it.
      r.agents_cpu_s += e.cpu_s;
      std::ofstream(r.launcher_log, std::ios::app)
          << "swarm: the agents' fork server (pid " << e.pid << ") exited with code " << e.code << "\n";
    } else {
      r.agents_cpu_s += e.cpu_s;
      r.sup.on_agent_exit(e.code, r.orders->killed_by_order(e.pid));
      // The world hears of every exit at once (dds/agent_exits.hpp): an agent dead
      // before its hello has no DDS presence that could tell it.
      if (const auto robot = r.fleet.robot_of(e.pid)) wire::report_agent_exit(r.dir.string(), {*robot, e.pid, e.code});
    }
  }
}

/// Until the world and the monitor have ended.
void supervise(Live& r, const scenario::Scenario& s, bool quiet, bool authenticated) {
  std::optional<RunProgress> progress;
  if (!quiet) progress.emplace(r.dir, s, isatty(STDERR_FILENO) != 0, authenticated);
  while (!r.sup.done()) {
    if (process::stop_requested() != 0) carry_out(r, r.sup.on_stop_signal(process::stop_count(), r.now_s()));
    reap(r);
    sample_agents_cpu(r);
    std::optional<std::uintmax_t> size;
    if (r.sup.wants_record_size()) {
      std::error_code ec;
      const auto n = fs::file_size(run_folder::path(r.dir, run_folder::File::kMetrics), ec);
      if (!ec) size = n;
    }
    carry_out(r, r.sup.tick(r.now_s(), size));
    if (progress) progress->tick(r.now_s());
    try {
      r.orders->serve(r.fleet, r.kids, r.launcher_log);
    } catch (const std::exception& e) {
      std::ofstream(r.launcher_log, std::ios::app) << "swarm: a process order failed: " << e.what() << "\n";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (progress) progress->finish(r.now_s());
}

/// Starts the monitor, the world, the process orders' reader and this host's agents.
void start_run(Live& r, const DdsLayout& layout, const std::string& launcher_xml, const std::vector<int>& local_ids) {
  // The monitor makes its participant only once the world listens (--after), as
  // this launcher and the agents do below: a participant made before the world
  // listens is heard only when it resends its discovery message (after most of
  // its lease: 8 s for the monitor's and this launcher's; the world looks for no
  // one). Each of them then learns of the world last, from its answer, and so
  // sends the handshake request of a secured run (security.hpp), which the
  // world, that knows it already, does not drop.
  std::error_code ec;
  fs::remove(run_folder::path(r.dir, run_folder::File::kWorldReady), ec);  // an earlier run's (--force)
  r.monitor = start(r.kids, monitor_command(r.plan, false));
  r.world = start(r.kids, world_command(r.plan));
  wait_for_world_ready(r.dir, r.world, 10.0);
  r.orders.emplace(layout.domain, launcher_xml);
  const double t0 = r.now_s();
  // In batches of 64, between which a stop signal is heard.
  for (std::size_t at = 0; at < local_ids.size() && process::stop_requested() == 0; at += 64) {
    r.fleet.start_all({local_ids.begin() + static_cast<std::ptrdiff_t>(at),
                       local_ids.begin() + static_cast<std::ptrdiff_t>(std::min(local_ids.size(), at + 64))});
  }
  if (!local_ids.empty()) {
    std::ofstream(r.launcher_log, std::ios::app)
        << "swarm: " << r.fleet.pids().size() << " agents started (" << (r.fleet.forks() ? "fork server" : "exec")
        << ") from " << t0 << " s to " << r.now_s() << " s after launch\n";
  }
}

/// run_failed in the record, written by the monitor (the record's only writer)
/// now that it has ended: events.csv and run.sqlite both get the row. When that
/// cannot be done, neither does, and launcher.log and stderr say so.
void record_run_failed(Live& r, long long step, const std::string& message) {
  std::string why;
  try {
    const pid_t pid = start(r.kids, add_event_command(r.plan, step, "run_failed", message));
    for (const auto& e : r.kids.wait_for({pid}, 30.0)) {
      if (e.pid == pid && e.code != 0) why = "monitor --add-event exited with code " + std::to_string(e.code);
    }
    if (r.kids.running(pid)) {
      r.kids.signal(pid, SIGKILL);
      r.kids.wait_for({pid}, 5.0);
      why = "monitor --add-event did not end within 30 s";
    }
  } catch (const std::exception& e) {
    why = e.what();
  }
  if (why.empty()) return;
  const std::string line = "swarm: run_failed is not in the record (" + why + ", see " + r.plan.file(run_folder::File::kMonitorLog) + ")";
  std::ofstream(r.launcher_log, std::ios::app) << line << "\n";
  std::cerr << line << "\n";
}

/// What every child's command is made from. A lease must outlast the CPU
/// starvation of a crowded start-up: 1 s up to 200 agents on a host, then 1 s
/// per 200 agents (a dead robot is noticed later).
RunPlan plan_of(const RunOptions& opt, const scenario::Scenario& s, const fs::path& dir, const RunDds& dds) {
  RunPlan p;
  p.bin = self_dir();
  p.dir = dir.string();
  p.domain = dds.layout().domain;
  p.shards = dds.layout().shards;
  p.shard_size = dds.shard_size();
  p.lease_s = opt.lease_s > 0 ? opt.lease_s : std::max(1.0, s.robots / 200.0);
  p.startup_timeout_s = opt.startup_timeout_s > 0 ? opt.startup_timeout_s : opt.distributed ? 600.0 : 60.0 + 0.1 * s.robots;
  p.realtime_delivery = opt.realtime_delivery;
  p.monitor_nice = opt.monitor_nice;
  p.agent_nice = opt.agent_nice;
  p.agent_command = s.agent_command;
  p.agent_spawn = opt.agent_spawn;
  return p;
}

}  // namespace

std::string tool_dir() { return self_dir(); }

int run(const RunOptions& opt) {
  const auto t_launch = Clock::now();
  const double launch_epoch = epoch_now();
  scenario::Scenario s;
  std::vector<int> local_ids;
  std::optional<RunDir> dir;
  try {
    s = scenario::load(opt.scenario, opt.overrides);
    // The robot program must be startable here before anything starts (none runs here without local ids).
    if (!opt.distributed || !opt.local_ids.empty()) {
      check_agent_command(s.agent_command, self_dir(), opt.scenario.value_or("(defaults)"));
      check_agent_spawn(opt.agent_spawn, s.agent_command, self_dir());
    }
    local_ids = local_ids_of(opt, s.robots);
    dir.emplace(opt, s);
  } catch (const scenario::ScenarioError& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    return exit_code::kBadInput;
  } catch (const InputError& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    return exit_code::kBadInput;
  }
  std::optional<RunDds> dds;
  try {
    dds.emplace(opt, s, dir->path());
  } catch (const std::exception& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    return exit_code::kFailed;
  }
  RunPlan plan = plan_of(opt, s, dir->path(), *dds);
  plan.launch_epoch = launch_epoch;
  // The run's id and secret: every process of the run gets them (SWARM_RUN_ID,
  // SWARM_RUN_SECRET; dds/secret for `swarm fault` and other hosts) and marks
  // its writers with an HMAC under the secret (common/vouch.hpp), so that no
  // other writer of a topic is obeyed, whoever has read the run id.
  const std::string run_id = new_run_id();
  setenv("SWARM_RUN_ID", run_id.c_str(), 1);
  try {
    const std::string secret = vouch::new_secret();
    setenv("SWARM_RUN_SECRET", secret.c_str(), 1);
    write_run_key(run_folder::path(dir->path(), run_folder::File::kSecret), run_id, secret);
  } catch (const std::exception& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    return exit_code::kFailed;
  }
  if (opt.distributed) announce_distributed(opt, s, dir->path(), *dds, local_ids, plan.lease_s, run_id);

  process::record_stop_signals();
  const CpuLatencyHold cpu_latency(opt.cpu_latency == "auto");
  Live r(plan, dir->path());
  r.t_launch = t_launch;
  try {
    start_run(r, dds->layout(), dds->launcher_xml(), local_ids);
  } catch (const std::exception& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    r.kids.stop_all(2.0);
    return exit_code::kFailed;
  }
  supervise(r, s, opt.quiet, dds->secure());
  r.orders->thaw_all(r.kids);
  // Agents got their stop frames; whatever still runs is told to stop, then killed.
  for (const auto& e : r.kids.stop_all(5.0)) r.agents_cpu_s += e.cpu_s;

  nlohmann::json j = read_monitor_summary(dir->path(), s);
  LauncherFacts f;
  f.outcome = r.sup.finish(j.value("completed", false));
  f.robot_program = robot_program_name(s);
  // A run folder that filled up: the children's own lines are lost with it (their logs are there).
  const bool full = f.outcome.status != "completed" && file_system_full(dir->path());
  if (full) {
    f.outcome.message += (f.outcome.message.empty() ? "" : "; ") + std::string("no space left on device: the file system of ") +
                         dir->path().string() + " is full (its logs may end early)";
  }
  // A start-up that timed out: the world's own line (what lagged), not only its exit code
  // (a failure already told better, such as agents that refused their input, is kept).
  if (f.outcome.status == "failed" && !full && f.outcome.message.rfind("world_server exited with code", 0) == 0) {
    if (const auto why = world_startup_failure(dir->path())) {
      f.outcome.message = "world_server: " + *why + " (see " + plan.file(run_folder::File::kWorldLog) + ")";
    }
  }
  // Agents that failed on their own: the program's first error line, here rather than in agents.log only.
  if (f.outcome.status == "failed" && r.sup.agents_exited_early() > 0) {
    const std::string said = first_error_line(plan.file(run_folder::File::kAgentsLog), f.robot_program);
    f.outcome.message += said.empty() ? " (see " + plan.file(run_folder::File::kAgentsLog) + ")" : "; " + f.robot_program + " said: " + said;
  }
  f.wall_s = std::chrono::duration<double>(Clock::now() - t_launch).count();
  f.domain = dds->layout().domain;
  f.agent_processes = static_cast<int>(r.fleet.pids().size());
  if (f.agent_processes > 0) f.agent_spawn = r.fleet.forks() ? "fork" : "exec";
  f.distributed = opt.distributed;
  f.secure = dds->secure();
  f.local_ids = local_ids;
  f.host = opt.host;
  f.agents_exited_early = r.sup.agents_exited_early();
  f.cpu_latency_held = cpu_latency.held();
  f.monitor_restarts = r.sup.monitor_restarts();
  f.process_orders = r.orders->carried_out();
  f.rejected_process_orders = r.orders->rejected();
  f.world_cpu_s = r.world_cpu_s;
  f.monitor_cpu_s = r.monitor_cpu_s;
  f.agents_cpu_s = r.agents_cpu_s;
  f.agents_at_first_step = r.agents_at_first_step;
  f.agents_at_last_step = r.agents_at_last_step;
  merge_summary(j, dir->path(), f);
  provenance::stamp(j);
  try {
    run_folder::write_summary(dir->path(), j);
  } catch (const std::exception& e) {
    // The folder then has no summary: it is incomplete (run_folder_state), never half a summary.
    std::cerr << "swarm: " << e.what() << "; the run's record in " << dir->path().string() << " is incomplete\n";
    return exit_code::kFailed;
  }
  if (f.outcome.status == "failed") record_run_failed(r, j.value("steps_done", 0LL), f.outcome.message);
  int code = f.outcome.code;
  if (s.record_mcap) code = record_mcap(dir->path().string(), code);
  // --quiet: nothing on success (the record says it all); a failure is still told.
  if (!opt.quiet || code != exit_code::kOk) print_summary(dir->path(), j);
  if (!f.outcome.message.empty()) std::cerr << "swarm: " << f.outcome.message << "\n";
  return code;
}

}  // namespace swarm::launcher
