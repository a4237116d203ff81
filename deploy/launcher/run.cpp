#include "launcher/run.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include "dds/agent_exits.hpp"
#include "launcher/agents.hpp"
#include "launcher/cyclone_config.hpp"
#include "launcher/fleet.hpp"
#include "launcher/orders.hpp"
#include "launcher/ids.hpp"
#include "launcher/process.hpp"
#include "launcher/security.hpp"
#include "scenario/scenario.hpp"

namespace swarm::launcher {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string self_dir() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

std::string default_run_dir() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return "runs/" + std::string(buf) + "-" + std::to_string(getpid());
}

double epoch_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  if (!out) throw std::runtime_error("cannot write " + p.string());
  out << text;
}

/// Reads the world's progress file: step, steps, alive.
bool read_progress(const fs::path& p, long long& step, long long& steps, int& alive) {
  std::ifstream in(p);
  return static_cast<bool>(in >> step >> steps >> alive);
}

/// The last row of metrics.csv, by column name (empty without rows).
std::map<std::string, double> read_last_metrics(const fs::path& p) {
  std::ifstream in(p);
  std::string header, line, last;
  std::map<std::string, double> out;
  if (!std::getline(in, header)) return out;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  std::stringstream hs(header), ls(last);
  std::string name, value;
  while (std::getline(hs, name, ',') && std::getline(ls, value, ',')) {
    try {
      out[name] = std::stod(value);
    } catch (const std::exception&) {
    }
  }
  return out;
}

void append_event(const fs::path& dir, long long step, const std::string& kind, const std::string& detail) {
  std::ofstream out(dir / "events.csv", std::ios::app);
  out << step << ',' << kind << ",-1,\"" << detail << "\"\n";
}

void print_summary(const fs::path& dir, const nlohmann::json& j) {
  auto num = [&](const char* k) { return j.contains(k) ? j[k].dump() : std::string("?"); };
  std::cout << "run " << dir.string() << ": " << j.value("status", "?") << ", " << num("steps_done") << " of "
            << num("steps") << " steps, " << num("robots") << " robots, " << j.value("algorithm", "?") << ", "
            << j.value("mode", "?") << ", seed " << num("seed") << "\n";
  if (j.contains("coherent")) {
    std::cout << "  coherent: " << (j.value("coherent", false) ? "yes" : "no")
              << "   successful: " << (j.value("successful", false) ? "yes" : "no");
    if (!j["disconnected_at"].is_null()) std::cout << " (disconnected at step " << j["disconnected_at"] << ")";
    std::cout << "\n";
  }
  if (j.contains("means")) {
    const auto& m = j["means"];
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "  means over %d samples: edge connectivity %.2f, vertex connectivity %.2f, area %.0f, "
                  "area per robot %.0f, largest component %.1f\n"
                  "  odometry shares: forward %.3f, turn %.3f, reverse %.3f, stop %.3f\n",
                  m.value("rows", 0), m.value("edge_connectivity", 0.0), m.value("vertex_connectivity", 0.0),
                  m.value("area", 0.0), m.value("area_per_robot", 0.0), m.value("largest", 0.0),
                  m.value("forward", 0.0), m.value("turn", 0.0), m.value("reverse", 0.0), m.value("stop", 0.0));
    std::cout << buf;
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "  wall %.2f s (start-up %.2f s), dropped messages %s\n", j.value("wall_s", 0.0),
                j.value("startup_s", 0.0), num("dropped_messages").c_str());
  std::cout << buf;
  if (j.contains("message")) std::cout << "  " << j["message"].get<std::string>() << "\n";
}

/// 128 random bits in hex.
std::string new_run_id() {
  std::random_device rd;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%08x%08x%08x%08x", rd(), rd(), rd(), rd());
  return buf;
}

/// Frames the agents refused (each agent prints its count in agents.log at exit).
std::uint64_t agents_rejected_frames(const fs::path& log) {
  std::ifstream in(log);
  std::uint64_t total = 0;
  const std::string tag = "rejected_messages swarm_frame ";
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find(tag);
    if (at != std::string::npos) total += std::strtoull(line.c_str() + at + tag.size(), nullptr, 10);
  }
  return total;
}

/// The launcher's hold on its run folder: an exclusive flock on DIR/launcher.lock
/// (which names the holder's PID), kept until the launcher exits, however it
/// exits. Close-on-exec: no child inherits it, so a straggler process cannot keep
/// a folder held. Returns the descriptor, or -1 with `why` set.
int hold_run_dir(const fs::path& dir, std::string& why) {
  const std::string p = (dir / "launcher.lock").string();
  const int fd = open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    why = "cannot create " + p;
    return -1;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {0};
    const ssize_t got = pread(fd, buf, sizeof buf - 1, 0);
    std::string holder(buf, got > 0 ? static_cast<std::size_t>(got) : 0);
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    why = "a running run holds this folder" + (holder.empty() ? std::string() : " (launcher pid " + holder + ")") +
          "; give another --out";
    close(fd);
    return -1;
  }
  const std::string me = std::to_string(getpid()) + "\n";
  if (ftruncate(fd, 0) != 0 || pwrite(fd, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
    // The lock holds without the PID in it; the PID only makes the refusal clearer.
  }
  return fd;
}

/// While it lives, asks the kernel to keep every CPU's wake-up latency at zero
/// (the PM QoS interface /dev/cpu_dma_latency): idle cores poll instead of
/// halting. A lockstep step is a chain of hand-overs between processes; on a
/// virtual machine each wake of a halted core costs tens of microseconds (20
/// robots x 100,000 steps: 7.2 s of stepping with halting cores, 2.9 s
/// without). The cost: idle cores spin while the run runs. Needs write access
/// to the device (root); held() says whether it was granted.
class CpuLatencyHold {
 public:
  explicit CpuLatencyHold(bool want) {
    if (!want) return;
    fd_ = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    const std::int32_t zero = 0;
    if (fd_ >= 0 && write(fd_, &zero, sizeof zero) != static_cast<ssize_t>(sizeof zero)) {
      close(fd_);
      fd_ = -1;
    }
  }
  ~CpuLatencyHold() {
    if (fd_ >= 0) close(fd_);  // the kernel drops the request with the descriptor
  }
  CpuLatencyHold(const CpuLatencyHold&) = delete;
  CpuLatencyHold& operator=(const CpuLatencyHold&) = delete;
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

/// Waits (at most `timeout_s`) until the world holds its discovery port on every
/// shard's domain, so that the first discovery message of a participant made
/// after this reaches it.
void wait_for_world_ports(const DdsLayout& l, double timeout_s) {
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  for (int k = 0; k < l.shards; ++k) {
    while (!udp_port_bound(discovery_port(l.domain + k, 0)) && Clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
}

}  // namespace

std::string tool_dir() { return self_dir(); }

int run(const RunOptions& opt) {
  const auto t_launch = Clock::now();
  const double launch_epoch = epoch_now();
  scenario::Scenario s;
  try {
    s = scenario::load(opt.scenario, opt.overrides);
    // The robot program must be startable here before anything starts (none runs here without local ids).
    if (!opt.distributed || !opt.local_ids.empty()) check_agent_command(s.agent_command, self_dir(), opt.scenario.value_or("(defaults)"));
  } catch (const scenario::ScenarioError& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    return 2;
  }
  // Which agents run here: all of them, or in a distributed run the --local-ids slice.
  std::vector<int> local_ids;
  if (opt.distributed) {
    if (opt.host.empty()) {
      std::cerr << "swarm: --host: missing: --distributed needs this host's address (the one other hosts reach)\n";
      return 2;
    }
    if (!is_ipv4(opt.host)) {
      std::cerr << "swarm: --host: value '" << opt.host << "': not an IPv4 address\n";
      return 2;
    }
    try {
      local_ids = parse_id_spec(opt.local_ids, s.robots);
    } catch (const IdSpecError& e) {
      std::cerr << "swarm: --local-ids: value '" << opt.local_ids << "': " << e.what() << "\n";
      return 2;
    }
  } else {
    if (!opt.host.empty() || !opt.local_ids.empty()) {
      std::cerr << "swarm: " << (opt.host.empty() ? "--local-ids: value '" + opt.local_ids : "--host: value '" + opt.host)
                << "': only with --distributed\n";
      return 2;
    }
    for (int i = 0; i < s.robots; ++i) local_ids.push_back(i);
  }

  const fs::path dir = opt.out ? fs::path(*opt.out) : fs::path(default_run_dir());
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    std::cerr << "swarm: --out: value '" << dir.string() << "': cannot create the folder\n";
    return 2;
  }
  // One launcher per run folder: a second one into a running run's folder is
  // refused, and a finished run is overwritten only on request.
  struct Hold {
    int fd = -1;
    ~Hold() {
      if (fd >= 0) close(fd);
    }
  } hold;
  {
    std::string why;
    hold.fd = hold_run_dir(dir, why);
    if (hold.fd < 0) {
      std::cerr << "swarm: --out: value '" << dir.string() << "': " << why << "\n";
      return 2;
    }
    for (const char* f : {"summary.json", "metrics.csv"}) {
      if (!opt.force && fs::exists(dir / f, ec)) {
        std::cerr << "swarm: --out: value '" << dir.string() << "': holds a finished run (" << f
                  << "); give --force to overwrite it\n";
        return 2;
      }
    }
  }
  fs::create_directories(dir / "logs", ec);
  fs::create_directories(dir / "dds", ec);
  if (ec) {
    std::cerr << "swarm: --out: value '" << dir.string() << "': cannot create the folder\n";
    return 2;
  }
  write_file(dir / "scenario.yaml", scenario::to_yaml(s));
  for (const fs::path& stale : {dir / "summary.json", dir / "progress", dir / "world_stats.json",
                                dir / "agent_exits", dir / "dds" / "distributed.json"}) {
    fs::remove(stale, ec);
  }

  DdsLayout layout;
  const int shard_size = opt.shard_size > 0 ? opt.shard_size : default_shard_size(s.robots);
  layout.shards = (s.robots + shard_size - 1) / shard_size;
  // The run's domains stay held until this function returns (or the launcher dies).
  struct Locks {
    std::vector<int> fds;
    ~Locks() {
      for (int fd : fds) close(fd);
    }
  } domain_locks;
  layout.domain = pick_free_domain(static_cast<int>(getpid() % 200), layout.shards, domain_locks.fds);
  if (opt.distributed) layout.host = layout.world_host = layout.monitor_host = opt.host;
  // DDS Security: the run's own CA and one identity per role (launcher/security.hpp).
  const std::string pki = fs::absolute(security::pki_dir(dir.string())).string();
  fs::remove_all(pki, ec);
  const bool secure = opt.security.value_or(opt.distributed);
  if (secure) {
    try {
      security::make_run_pki(pki, {layout.domain, layout.domain + layout.shards - 1, s.robots, shard_size});
    } catch (const std::exception& e) {
      std::cerr << "swarm: " << e.what() << "\n";
      return 1;
    }
  }
  auto secured = [&](const std::string& xml, const std::string& identity) {
    return secure ? security::with_security(xml, security::security_section(pki, identity)) : xml;
  };
  write_file(dir / "dds" / "world.xml", secured(cyclone_xml(layout, Role::kWorld), security::kWorld));
  write_file(dir / "dds" / "monitor.xml", secured(cyclone_xml(layout, Role::kMonitor), security::kMonitor));
  write_file(dir / "dds" / "watch.xml", secured(cyclone_xml(layout, Role::kWatcher), security::kWatcher));  // swarm watch, swarm fault
  const std::string launcher_xml = secured(cyclone_xml(layout, Role::kWatcher), security::kLauncher);  // process orders
  // One file per shard for all its agents: each agent's identity is robot-<id>, from its environment.
  write_file(dir / "dds" / "agent.xml", secured(cyclone_xml(layout, Role::kAgent, 0), "${SWARM_IDENTITY}"));
  for (int k = 1; k < layout.shards; ++k) {
    write_file(dir / "dds" / ("agent-" + std::to_string(k) + ".xml"),
               secured(cyclone_xml(layout, Role::kAgent, k), "${SWARM_IDENTITY}"));
  }
  write_file(dir / "dds" / "domain", std::to_string(layout.domain) + "\n");
  const std::string bin = self_dir();
  const std::string scen = (dir / "scenario.yaml").string();
  const std::string domain = std::to_string(layout.domain);
  // A lease must outlast the CPU starvation of a crowded start-up: 1 s up to 200
  // agents on a host, then 1 s per 200 agents (a dead robot is noticed later).
  const double lease_s = opt.lease_s > 0 ? opt.lease_s : std::max(1.0, s.robots / 200.0);
  auto uri = [&](const std::string& name) { return "CYCLONEDDS_URI=file://" + fs::absolute(dir / "dds" / name).string(); };
  const double startup_timeout_s =
      opt.startup_timeout_s > 0 ? opt.startup_timeout_s : opt.distributed ? 600.0 : 60.0 + 0.1 * s.robots;
  FleetConfig fleet_config;
  fleet_config.bin_dir = bin;
  fleet_config.agent_command = s.agent_command;
  fleet_config.scenario = scen;
  fleet_config.domain = layout.domain;
  fleet_config.shard_size = shard_size;
  fleet_config.lease_s = lease_s;
  for (int k = 0; k < layout.shards; ++k) {
    fleet_config.shard_configs.push_back(
        fs::absolute(dir / "dds" / (k == 0 ? std::string("agent.xml") : "agent-" + std::to_string(k) + ".xml")).string());
  }
  fleet_config.log = (dir / "logs" / "agents.log").string();
  fleet_config.nice = opt.agent_nice;
  // The run's id: every process of the run gets it (SWARM_RUN_ID) and the world
  // marks its writers with it, so that no other writer of a topic is obeyed.
  const std::string run_id = new_run_id();
  setenv("SWARM_RUN_ID", run_id.c_str(), 1);
  if (opt.distributed) {
    DistributedInfo info;
    info.run_id = run_id;
    info.world = opt.host;
    info.domain = layout.domain;
    info.shards = layout.shards;
    info.shard_size = shard_size;
    info.lease_s = lease_s;
    info.robots = s.robots;
    info.local_ids = local_ids;
    write_file(dir / "dds" / "distributed.json", to_json_text(info));
    std::vector<int> remote;
    for (int i = 0, j = 0; i < s.robots; ++i) {
      if (j < static_cast<int>(local_ids.size()) && local_ids[static_cast<std::size_t>(j)] == i) ++j;
      else remote.push_back(i);
    }
    std::cerr << "swarm: distributed run " << dir.string() << ": world at " << opt.host << ", domain " << layout.domain
              << " (UDP ports " << discovery_port(layout.domain, 0) - 10 << "-" << discovery_port(layout.domain + layout.shards - 1, 0) + 1
              << "); on each other host: swarm agents " << dir.string() << " --ids "
              << (remote.empty() ? std::string("(none left)") : format_id_spec(remote)) << " --host THAT_HOST_ADDR"
              << " (copy the run folder there first)\n";
  }

  record_stop_signals();
  const CpuLatencyHold cpu_latency(opt.cpu_latency == "auto");

  Children kids;
  pid_t monitor = 0, world = 0;
  const std::vector<std::string> monitor_argv = {bin + "/monitor", "--scenario", scen, "--run-dir", dir.string(),
                                                 "--domain", domain};
  int monitor_restarts = 0;
  AgentFleet fleet(kids, fleet_config);
  // Process faults: the world orders, this launcher acts on the agents it started.
  const std::string launcher_log = (dir / "logs" / "launcher.log").string();
  std::optional<ProcessOrders> orders;
  std::string status = "completed";
  std::string message;
  int code = 0;
  try {
    // The world's and the monitor's own leases stay at their longer defaults: only
    // the agents' lease decides how soon a dead robot is noticed.
    monitor = kids.spawn(monitor_argv, {uri("monitor.xml")}, (dir / "logs" / "monitor.log").string(), opt.monitor_nice);
    world = kids.spawn({bin + "/world_server", "--scenario", scen, "--run-dir", dir.string(), "--domain", domain,
                        "--shard-size", std::to_string(shard_size), "--realtime-delivery", opt.realtime_delivery, "--launch-epoch", std::to_string(launch_epoch), "--startup-timeout",
                        std::to_string(startup_timeout_s)},
                       {uri("world.xml")}, (dir / "logs" / "world.log").string());
    // Participants made before the world listens are heard only when they resend
    // their discovery message (after most of their lease: 8 s for this launcher's).
    wait_for_world_ports(layout, 10.0);
    orders.emplace(layout.domain, launcher_xml);
    for (int i : local_ids) {
      if (stop_signal() != 0) break;
      fleet.start(i);
    }
  } catch (const std::exception& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    kids.stop_all(2.0);
    return 1;
  }

  const bool tty = isatty(STDERR_FILENO) && !opt.quiet;
  bool world_done = false, monitor_done = false;
  int agents_lost = 0;
  auto last_print = Clock::now() - std::chrono::seconds(1);
  bool interrupting = false;
  // A process asked to stop gets this long before it is killed.
  constexpr auto kGrace = std::chrono::seconds(20);
  std::optional<Clock::time_point> world_asked, monitor_asked, world_ended;
  std::uintmax_t monitor_record_size = 0;
  double world_cpu_s = 0.0, monitor_cpu_s = 0.0, agents_cpu_s = 0.0;
  auto monitor_progress = Clock::now();
  auto ask = [&](pid_t pid, std::optional<Clock::time_point>& when) {
    kids.signal(pid, SIGTERM);
    if (!when) when = Clock::now();
  };
  while (!(world_done && monitor_done)) {
    const auto now = Clock::now();
    if (stop_signal() != 0 && !interrupting) {
      interrupting = true;
      status = "interrupted";
      code = 130;
      // The world ends the run and tells the monitor, which records it and exits.
      if (!world_done) ask(world, world_asked);
      else ask(monitor, monitor_asked);
    }
    if (stop_signals() >= 2) {
      // A second Ctrl-C: no more waiting.
      kids.signal_all(SIGKILL);
    }
    for (const auto& e : kids.reap()) {
      if (e.pid == world) world_cpu_s = e.cpu_s;
      else if (e.pid == monitor) monitor_cpu_s = e.cpu_s;
      else agents_cpu_s += e.cpu_s;
      if (e.pid == world) {
        world_done = true;
        world_ended = now;
        if (e.code != 0 && status != "interrupted") {
          status = "failed";
          message = "world_server exited with code " + std::to_string(e.code) + " (see " +
                    (dir / "logs" / "world.log").string() + ")";
          code = 1;
        }
        if (!monitor_done && e.code != 0) ask(monitor, monitor_asked);
      } else if (e.pid == monitor && !world_done && e.code != 0 && !monitor_asked && monitor_restarts < 3) {
        // The monitor died mid-run: a replacement resumes the same run folder at once,
        // while the world still holds the snapshots the dead one had not acknowledged.
        ++monitor_restarts;
        auto argv = monitor_argv;
        argv.push_back("--resume");
        try {
          monitor = kids.spawn(argv, {uri("monitor.xml")}, (dir / "logs" / "monitor.log").string(), opt.monitor_nice);
        } catch (const std::exception& ex) {
          monitor_done = true;
          status = "failed";
          message = std::string("could not restart the monitor: ") + ex.what();
          code = 1;
          ask(world, world_asked);
        }
      } else if (e.pid == monitor) {
        monitor_done = true;
        // Exit 0 means it recorded the final snapshot; the world may still be flushing.
        if (!world_done && e.code != 0) {
          status = "failed";
          message = "monitor exited with code " + std::to_string(e.code) + " before the run ended (see " +
                    (dir / "logs" / "monitor.log").string() + ")";
          code = 1;
          ask(world, world_asked);
        }
      } else {
        // A clean exit is an agent told to stop; anything else is a robot failure,
        // which the world records as the robot's loss while the run goes on. The
        // world hears of every exit at once (dds/agent_exits.hpp): an agent dead
        // before its hello has no DDS presence that could tell it.
        if (e.code != 0 && !orders->killed_by_order(e.pid)) ++agents_lost;
        if (const auto robot = fleet.robot_of(e.pid)) wire::report_agent_exit(dir.string(), {*robot, e.pid, e.code});
      }
    }
    // The monitor may still be working through its queue of snapshots: wait for
    // it while its record grows, but not forever.
    if (world_done && !monitor_done) {
      std::error_code size_ec;
      const auto size = fs::file_size(dir / "metrics.csv", size_ec);
      if (!size_ec && size != monitor_record_size) {
        monitor_record_size = size;
        monitor_progress = now;
      }
      const auto since = std::max(*world_ended, monitor_progress);
      if (now - since > std::chrono::seconds(30)) ask(monitor, monitor_asked);
    }
    if (world_asked && !world_done && now - *world_asked > kGrace) kids.signal(world, SIGKILL);
    if (monitor_asked && !monitor_done && now - *monitor_asked > kGrace) kids.signal(monitor, SIGKILL);
    if (tty && now - last_print > std::chrono::milliseconds(200)) {
      last_print = now;
      long long step = 0, steps = s.steps;
      int alive = s.robots;
      const bool started = read_progress(dir / "progress", step, steps, alive);
      const double el = std::chrono::duration<double>(now - t_launch).count();
      if (started) {
        std::fprintf(stderr, "\r[swarm] step %lld/%lld (%.0f%%)  alive %d/%d  %.1f s   ", step, steps,
                     100.0 * static_cast<double>(step) / static_cast<double>(steps), alive, s.robots, el);
      } else {
        std::fprintf(stderr, "\r[swarm] starting %d agents...  %.1f s   ", s.robots, el);
      }
      std::fflush(stderr);
    }
    try {
      orders->serve(fleet, kids, launcher_log);
    } catch (const std::exception& e) {
      std::ofstream(launcher_log, std::ios::app) << "swarm: a process order failed: " << e.what() << "\n";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (tty) std::fprintf(stderr, "\n");
  orders->thaw_all(kids);
  // Agents got their stop frames; whatever still runs is told to stop, then killed.
  for (const auto& e : kids.stop_all(5.0)) agents_cpu_s += e.cpu_s;
  const double wall_s = std::chrono::duration<double>(Clock::now() - t_launch).count();

  nlohmann::json j;
  {
    std::ifstream in(dir / "summary.json");
    if (in) {
      try {
        in >> j;
      } catch (const std::exception&) {
        j = nlohmann::json::object();
      }
    }
  }
  if (j.is_null() || !j.is_object()) {
    j = nlohmann::json::object();
    j["robots"] = s.robots;
    j["steps"] = s.steps;
    j["seed"] = s.seed;
    j["mode"] = scenario::to_string(s.mode);
    j["algorithm"] = scenario::to_string(s.algorithm);
    j["successful"] = false;
  }
  if (status == "completed" && !j.value("completed", false)) {
    status = "failed";
    code = 1;
    if (message.empty()) message = "the monitor did not record the final step";
  }
  j["status"] = status;
  j["wall_s"] = wall_s;
  j["run_dir"] = dir.string();
  j["domain"] = layout.domain;
  j["agent_processes"] = static_cast<int>(fleet.pids().size());
  j["distributed"] = opt.distributed;
  j["security"] = secure ? "on" : "off";
  if (opt.distributed) {
    j["local_ids"] = local_ids;
    j["host"] = opt.host;
  }
  {
    // The robots still alive at the last recorded sample.
    const auto metrics = read_last_metrics(dir / "metrics.csv");
    if (metrics.count("alive")) j["alive"] = static_cast<int>(metrics.at("alive"));
  }
  j["agents_exited_early"] = agents_lost;
  j["cpu_latency_held"] = cpu_latency.held();
  j["monitor_restarts_by_launcher"] = monitor_restarts;
  j["process_orders_carried_out"] = orders->carried_out();
  {
    // Messages refused because they claimed what is not theirs, by topic: the
    // world's (commands, hellos), the monitor's (snapshots), this launcher's
    // (process orders) and the agents' (frames).
    nlohmann::json r = j.value("rejected_messages", nlohmann::json::object());
    std::ifstream in(dir / "world_stats.json");
    try {
      nlohmann::json w;
      if (in >> w) r.update(w.value("rejected_messages", nlohmann::json::object()));
    } catch (const std::exception&) {
    }
    r["swarm_process"] = orders->rejected();
    r["swarm_frame"] = agents_rejected_frames(dir / "logs" / "agents.log");
    j["rejected_messages"] = r;
  }
  // CPU seconds each part used over the whole run (start-up and shut-down included).
  j["cpu_s"] = {{"world", world_cpu_s}, {"monitor", monitor_cpu_s}, {"agents", agents_cpu_s}};
  // True when the record is a function of the seed alone: a lockstep run in which
  // the world decided nothing on the wall clock (no robot lost, hung or given up).
  j["seed_determined"] = false;
  {
    std::ifstream in(dir / "world_stats.json");
    if (in) {
      try {
        nlohmann::json w;
        in >> w;
        j["world_cpu_share"] = w.value("cpu_share", 0.0);
        j["seed_determined"] = w.value("seed_determined", false);
      } catch (const std::exception&) {
      }
    }
  }
  if (!message.empty()) j["message"] = message;
  write_file(dir / "summary.json", j.dump(2) + "\n");
  if (status == "failed") append_event(dir, j.value("steps_done", 0LL), "run_failed", message);
  print_summary(dir, j);
  if (!message.empty()) std::cerr << "swarm: " << message << "\n";
  return code;
}

}  // namespace swarm::launcher
