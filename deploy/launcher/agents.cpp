#include "launcher/agents.hpp"
#include "common/run_folder.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "common/exit_codes.hpp"
#include "dds/agent_exits.hpp"
#include "dds/dds.hpp"
#include "launcher/fleet.hpp"
#include "launcher/ids.hpp"
#include "launcher/orders.hpp"
#include "process/children.hpp"
#include "launcher/security.hpp"
#include "scenario/scenario.hpp"

namespace swarm::launcher {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string hostname() {
  char buf[256] = {0};
  gethostname(buf, sizeof buf - 1);
  return buf;
}

}  // namespace

std::string to_json_text(const DistributedInfo& info) {
  nlohmann::json j;
  j["world"] = info.world;
  j["domain"] = info.domain;
  j["shards"] = info.shards;
  j["shard_size"] = info.shard_size;
  j["lease_s"] = info.lease_s;
  j["robots"] = info.robots;
  j["local_ids"] = info.local_ids;
  if (!info.run_id.empty()) j["run_id"] = info.run_id;
  return j.dump(2) + "\n";
}

DistributedInfo read_distributed(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the file (is it the folder of a `swarm run --distributed`?)");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception&) {
    throw InputError(path + ": not valid JSON");
  }
  if (!j.is_object()) throw InputError(path + ": not a JSON object");
  DistributedInfo info;
  auto get = [&](const char* key, auto& out) {
    if (!j.contains(key)) throw InputError(path + ": key '" + key + "': missing");
    try {
      j.at(key).get_to(out);
    } catch (const std::exception&) {
      throw InputError(path + ": key '" + key + "': value '" + j.at(key).dump() + "': wrong type");
    }
  };
  get("world", info.world);
  get("domain", info.domain);
  get("shards", info.shards);
  get("shard_size", info.shard_size);
  get("lease_s", info.lease_s);
  get("robots", info.robots);
  if (j.contains("local_ids")) get("local_ids", info.local_ids);
  if (j.contains("run_id")) get("run_id", info.run_id);
  if (!is_ipv4(info.world)) throw InputError(path + ": key 'world': value '" + info.world + "': not an IPv4 address");
  auto positive = [&](const char* key, double v) {
    if (!(v > 0)) throw InputError(path + ": key '" + key + "': value '" + j.at(key).dump() + "': must be positive");
  };
  positive("domain", info.domain);
  positive("shards", info.shards);
  positive("shard_size", info.shard_size);
  positive("lease_s", info.lease_s);
  positive("robots", info.robots);
  if (info.shards != (info.robots + info.shard_size - 1) / info.shard_size) {
    throw InputError(path + ": key 'shards': value '" + std::to_string(info.shards) + "': does not fit robots " +
                     std::to_string(info.robots) + " and shard_size " + std::to_string(info.shard_size));
  }
  return info;
}

bool is_ipv4(const std::string& addr) {
  in_addr a{};
  return inet_pton(AF_INET, addr.c_str(), &a) == 1;
}

std::string local_address_towards(const std::string& addr) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(7400);
  if (inet_pton(AF_INET, addr.c_str(), &to.sin_addr) != 1) return "";
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return "";
  std::string out;
  sockaddr_in me{};
  socklen_t len = sizeof me;
  // A connected UDP socket sends nothing: the kernel only picks the route and its source address.
  if (connect(fd, reinterpret_cast<sockaddr*>(&to), sizeof to) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&me), &len) == 0) {
    char buf[INET_ADDRSTRLEN] = {0};
    if (inet_ntop(AF_INET, &me.sin_addr, buf, sizeof buf)) out = buf;
  }
  close(fd);
  return out;
}

DdsLayout distributed_layout(const DistributedInfo& info, const std::string& host) {
  DdsLayout l;
  l.domain = info.domain;
  l.shards = info.shards;
  l.host = host;
  l.world_host = info.world;
  l.monitor_host = info.world;
  return l;
}

namespace {

/// What `swarm agents` runs: the run's distributed.json and scenario, the slice of ids, this host's address.
struct Slice {
  DistributedInfo info;
  scenario::Scenario s;
  std::vector<int> ids;
  std::string host;
};

/// Reads and checks the run folder and the options. Throws InputError.
Slice read_slice(const AgentsOptions& opt, const fs::path& dir) {
  Slice sl;
  sl.info = read_distributed(run_folder::path(dir, run_folder::File::kDistributed).string());
  if (opt.world) {
    if (!is_ipv4(*opt.world)) throw InputError("--world: value '" + *opt.world + "': not an IPv4 address");
    sl.info.world = *opt.world;
  }
  const fs::path scenario_path = run_folder::path(dir, run_folder::File::kScenario);
  if (!fs::exists(scenario_path)) throw InputError(scenario_path.string() + ": no such file");
  try {
    sl.s = scenario::load(scenario_path.string(), {});
    check_agent_command(sl.s.agent_command, opt.bin_dir, scenario_path.string());
    check_agent_spawn(opt.agent_spawn, sl.s.agent_command, opt.bin_dir);
  } catch (const scenario::ScenarioError& e) {
    throw InputError(e.what());
  }
  if (sl.s.robots != sl.info.robots) {
    throw InputError(run_folder::path(dir, run_folder::File::kDistributed).string() + ": key 'robots': value '" +
                     std::to_string(sl.info.robots) + "': scenario.yaml has " + std::to_string(sl.s.robots));
  }
  try {
    sl.ids = parse_id_spec(opt.ids, sl.s.robots);
  } catch (const IdSpecError& e) {
    throw InputError("--ids: value '" + opt.ids + "': " + e.what());
  }
  if (sl.ids.empty()) throw InputError("--ids: value '" + opt.ids + "': no ids");
  for (int id : sl.ids) {
    for (int local : sl.info.local_ids) {
      if (id == local) {
        throw InputError("--ids: value '" + opt.ids + "': robot " + std::to_string(id) +
                         " runs on the world's host (local_ids in distributed.json)");
      }
    }
  }
  if (opt.host) {
    if (!is_ipv4(*opt.host)) throw InputError("--host: value '" + *opt.host + "': not an IPv4 address");
    sl.host = *opt.host;
  } else {
    sl.host = local_address_towards(sl.info.world);
    if (sl.host.empty()) throw InputError("--host: no route to the world at " + sl.info.world + "; give --host ADDR");
  }
  return sl;
}

/// Runs the fleet's agents until all have exited; counts the clean and the early exits.
void supervise_agents(process::Children& kids, AgentFleet& fleet, ProcessOrders& orders, const fs::path& dir,
                      const std::string& log, int& clean, int& early) {
  std::optional<Clock::time_point> asked;
  bool killed = false;
  // Until every agent has exited (the fork server, a child too, is no agent).
  auto agents_left = [&] { return kids.count() - (kids.running(fleet.server_pid()) ? 1 : 0); };
  while (agents_left() > 0) {
    if (process::stop_requested() != 0 && !asked) {
      // Ctrl-C or SIGTERM: the agents stop (exit 0) on SIGTERM.
      kids.signal_all(SIGTERM);
      asked = Clock::now();
    }
    if (!killed && (process::stop_count() >= 2 || (asked && Clock::now() - *asked > std::chrono::seconds(10)))) {
      kids.signal_all(SIGKILL);
      killed = true;
    }
    for (const auto& e : kids.reap()) {
      if (fleet.is_server(e.pid)) continue;
      if (e.code == 0 || orders.killed_by_order(e.pid)) ++clean;
      else ++early;
      // Heard by the world when it shares this folder (loopback, a shared file system).
      if (const auto robot = fleet.robot_of(e.pid)) wire::report_agent_exit(dir.string(), {*robot, e.pid, e.code});
    }
    try {
      orders.serve(fleet, kids, log);
    } catch (const std::exception& e) {
      std::ofstream(log, std::ios::app) << "swarm agents: a process order failed: " << e.what() << "\n";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace

int agents(const AgentsOptions& opt) {
  const fs::path dir(opt.run_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    std::cerr << "swarm agents: RUN_DIR: value '" << opt.run_dir << "': no such folder\n";
    return exit_code::kBadInput;
  }
  Slice sl;
  try {
    sl = read_slice(opt, dir);
  } catch (const InputError& e) {
    std::cerr << "swarm agents: " << e.what() << "\n";
    return exit_code::kBadInput;
  }
  const DistributedInfo& info = sl.info;
  const std::vector<int>& ids = sl.ids;
  const std::string& host = sl.host;

  const std::string tag = "agents-" + hostname() + "-" + std::to_string(getpid());
  const fs::path cfg_dir = fs::absolute(run_folder::path(dir, run_folder::File::kDds) / tag);
  fs::create_directories(cfg_dir, ec);
  fs::create_directories(run_folder::path(dir, run_folder::File::kLogs), ec);
  FleetConfig fc;
  fc.bin_dir = opt.bin_dir;
  fc.agent_command = sl.s.agent_command;
  fc.scenario = fs::absolute(run_folder::path(dir, run_folder::File::kScenario)).string();
  fc.domain = info.domain;
  fc.shard_size = info.shard_size;
  fc.lease_s = info.lease_s;
  fc.log = fs::absolute(run_folder::path(dir, run_folder::File::kLogs) / (tag + ".log")).string();
  fc.nice = opt.agent_nice;
  fc.spawn = opt.agent_spawn;
  const DdsLayout layout = distributed_layout(info, host);
  // A secured run: the folder's copy carries every agent's credentials (RUN_DIR/security).
  const std::string pki = fs::absolute(security::pki_dir(dir.string())).string();
  auto secured = [&](const std::string& xml, const std::string& identity) {
    return security::run_secured(dir.string()) ? security::with_security(xml, security::security_section(pki, identity))
                                               : xml;
  };
  // This host's agents (and its order reader) know the run's world by its id
  // and the secret in the folder's copy (dds/secret, 0600, copied over SSH).
  if (!info.run_id.empty()) setenv("SWARM_RUN_ID", info.run_id.c_str(), 1);
  if (const wire::RunKey key = wire::read_run_key(run_folder::path(dir, run_folder::File::kSecret).string()); !key.secret.empty()) {
    setenv("SWARM_RUN_ID", key.id.c_str(), 1);
    setenv("SWARM_RUN_SECRET", key.secret.c_str(), 1);
  }
  // Process faults: the world's orders for this slice's robots are carried out here.
  std::optional<ProcessOrders> orders;
  try {
    for (int k = 0; k < info.shards; ++k) {
      const fs::path p = cfg_dir / ("agent-" + std::to_string(k) + ".xml");
      std::ofstream out(p);
      out << secured(cyclone_xml(layout, Role::kAgent, k), "${SWARM_IDENTITY}");
      if (!out) throw std::runtime_error("cannot write " + p.string());
      fc.shard_configs.push_back(p.string());
    }
    orders.emplace(info.domain, secured(cyclone_xml(layout, Role::kWatcher), security::kLauncher));
  } catch (const std::exception& e) {
    std::cerr << "swarm agents: " << e.what() << "\n";
    return exit_code::kFailed;
  }

  process::record_stop_signals();
  process::Children kids;
  AgentFleet fleet(kids, fc);
  std::cerr << "swarm agents: " << ids.size() << " agents (ids " << format_id_spec(ids) << ") at " << host
            << " for the world at " << info.world << ", domain " << info.domain << "; log " << fc.log << "\n";
  try {
    for (std::size_t at = 0; at < ids.size() && process::stop_requested() == 0; at += 64) {
      fleet.start_all({ids.begin() + static_cast<std::ptrdiff_t>(at),
                       ids.begin() + static_cast<std::ptrdiff_t>(std::min(ids.size(), at + 64))});
    }
  } catch (const std::exception& e) {
    std::cerr << "swarm agents: " << e.what() << "\n";
    kids.stop_all(2.0);
    return exit_code::kFailed;
  }
  int clean = 0, early = 0;
  supervise_agents(kids, fleet, *orders, dir, fc.log, clean, early);
  orders->thaw_all(kids);
  kids.stop_all(2.0);  // the fork server
  const int started = static_cast<int>(fleet.pids().size());
  const int never = static_cast<int>(ids.size()) - started;
  std::cout << "swarm agents: " << clean << " of " << ids.size() << " agents exited cleanly, " << early
            << " early" << (never > 0 ? ", " + std::to_string(never) + " not started" : std::string())
            << (process::stop_requested() != 0 ? " (interrupted)" : "") << "; log " << fc.log << "\n";
  if (process::stop_requested() != 0) return exit_code::kInterrupted;
  return early == 0 && never == 0 ? exit_code::kOk : exit_code::kFailed;
}

}  // namespace swarm::launcher
