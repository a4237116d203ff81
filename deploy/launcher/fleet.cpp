#include "launcher/fleet.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace swarm::launcher {

namespace {
bool executable_file(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec) && access(p.c_str(), X_OK) == 0;
}
}  // namespace

std::string find_agent_program(const std::string& program, const std::string& bin_dir) {
  if (program.empty()) return {};
  if (program.find('/') != std::string::npos) return executable_file(program) ? program : std::string();
  if (!bin_dir.empty() && executable_file(std::filesystem::path(bin_dir) / program)) {
    return (std::filesystem::path(bin_dir) / program).string();
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');) {
    if (d.empty()) continue;  // an empty entry (the current folder) is not searched: too surprising for a launcher
    const auto p = std::filesystem::path(d) / program;
    if (executable_file(p)) return p.string();
  }
  return {};
}

void check_agent_command(const std::vector<std::string>& command, const std::string& bin_dir, const std::string& origin) {
  std::string value;
  for (const auto& w : command) value += (value.empty() ? "" : " ") + w;
  if (command.empty()) throw scenario::ScenarioError(origin + ": key 'agent_command': value '': no program");
  if (find_agent_program(command.front(), bin_dir).empty()) {
    const std::string& p = command.front();
    throw scenario::ScenarioError(origin + ": key 'agent_command': value '" + value + "': " +
                                  (p.find('/') != std::string::npos
                                       ? "'" + p + "' is not an executable file"
                                       : "no executable '" + p + "' in " + bin_dir + " or on PATH"));
  }
}

bool forkable(const std::vector<std::string>& command, const std::string& bin_dir) {
  if (command.size() != 1) return false;
  const std::string exe = find_agent_program(command.front(), bin_dir);
  const std::string builtin = find_agent_program("robot_agent", bin_dir);
  std::error_code ec;
  return !exe.empty() && !builtin.empty() && std::filesystem::equivalent(exe, builtin, ec);
}

void check_agent_spawn(const std::string& spawn, const std::vector<std::string>& command, const std::string& bin_dir) {
  if (spawn != "fork" || forkable(command, bin_dir)) return;
  std::string value;
  for (const auto& w : command) value += (value.empty() ? "" : " ") + w;
  throw scenario::ScenarioError("--agent-spawn: value 'fork': agent_command '" + value +
                                "' is not the built-in robot_agent alone, the only program a fork server runs "
                                "(--agent-spawn auto or exec starts it)");
}

AgentFleet::AgentFleet(process::Children& kids, FleetConfig config) : kids_(kids), config_(std::move(config)) {
  config_.shard_size = std::max(1, config_.shard_size);
  forks_ = config_.spawn != "exec" && forkable(config_.agent_command, config_.bin_dir);
}

std::vector<std::string> AgentFleet::server_argv() const {
  // A robot writes its command line over the server's argv area (fork_server.hpp):
  // room for robot 0's and 16 more digits of id and domain.
  std::size_t longest = 16;
  for (const auto& w : argv(0)) longest += w.size() + 1;
  const std::string exe = find_agent_program("robot_agent", config_.bin_dir);
  std::vector<std::string> a = {exe, "--fork-server", "3"};
  std::size_t used = 0;
  for (const auto& w : a) used += w.size() + 1;
  a.push_back(std::string(longest > used ? longest - used : 1, ' '));
  return a;
}

process::ForkClient& AgentFleet::server() {
  if (client_) {
    if (!kids_.running(client_->server())) {
      throw std::runtime_error("the agents' fork server (pid " + std::to_string(client_->server()) +
                               ") has exited (see " + config_.log + ")");
    }
    return *client_;
  }
  // Its robots are orphaned to this process, which reaps them as its own children.
  process::become_subreaper();
  const auto [mine, theirs] = process::fork_socket();
  // LD_BIND_NOW: every symbol bound once, in the server, not lazily in each robot
  // (a robot's environment is the request's: without it).
  std::vector<std::string> env = {"LD_BIND_NOW=1", "SWARM_FORK_SERVER_SCENARIO=" + config_.scenario};
  if (!config_.pki_dir.empty()) env.push_back("SWARM_FORK_SERVER_PKI=" + config_.pki_dir);
  process::Spawn s = kids_.prepare(server_argv(), env, config_.log);
  s.pass_fd = theirs;
  pid_t pid = 0;
  try {
    pid = kids_.spawn(s);
  } catch (...) {
    close(mine);
    close(theirs);
    throw;
  }
  close(theirs);
  client_ = std::make_unique<process::ForkClient>(mine, pid, "the agents' fork server");
  return *client_;
}

std::vector<std::string> AgentFleet::argv(int robot) const {
  std::vector<std::string> a = config_.agent_command.empty() ? std::vector<std::string>{"robot_agent"} : config_.agent_command;
  // Not found (it was checked before the run started): the name as it is, so that the exec fails and the robot is lost.
  if (std::string exe = find_agent_program(a.front(), config_.bin_dir); !exe.empty()) a.front() = std::move(exe);
  for (std::string w : {std::string("--scenario"), config_.scenario, std::string("--id"), std::to_string(robot),
                        std::string("--domain"), std::to_string(config_.domain + shard_of(robot)),
                        std::string("--lease"), std::to_string(config_.lease_s)}) {
    a.push_back(std::move(w));
  }
  return a;
}

std::vector<std::string> AgentFleet::env(int robot) const {
  const auto k = static_cast<std::size_t>(shard_of(robot));
  if (robot < 0 || k >= config_.shard_configs.size()) {
    throw std::runtime_error("robot " + std::to_string(robot) + " has no shard configuration");
  }
  // SWARM_IDENTITY names the robot's credentials in a secured run's configuration (launcher/security.hpp).
  return {"CYCLONEDDS_URI=file://" + config_.shard_configs[k], "SWARM_IDENTITY=robot-" + std::to_string(robot)};
}

void AgentFleet::record(int robot, pid_t pid) {
  // An earlier PID keeps naming the robot, so that its exit, reaped later, is still the robot's.
  pid_[robot] = pid;
  robot_[pid] = robot;
}

pid_t AgentFleet::start(int robot) {
  const auto e = env(robot);
  // SIGTERM held until robot_agent has its handler: stopped during its start-up
  // (loading, argument parsing), an agent still exits 0, not by the signal.
  pid_t pid = 0;
  if (forks_) {
    // Forked by the fork server, as an exec from here would have started it.
    auto& srv = server();
    const auto a = argv(robot);
    pid = srv.fork(process::request_for(kids_.prepare(a, e, config_.log, config_.nice, /*hold_sigterm=*/true)));
    kids_.adopt(pid, a.front());
  } else {
    pid = kids_.spawn(argv(robot), e, config_.log, config_.nice, /*hold_sigterm=*/true);
  }
  record(robot, pid);
  return pid;
}

void AgentFleet::start_all(const std::vector<int>& robots) {
  if (!forks_) {
    for (int robot : robots) start(robot);
    return;
  }
  auto& srv = server();
  std::vector<process::ForkRequest> rs;
  for (int robot : robots) {
    rs.push_back(process::request_for(kids_.prepare(argv(robot), env(robot), config_.log, config_.nice, true)));
  }
  const auto forked = srv.fork_all(rs);
  std::string error;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (forked[i].pid > 0) {
      kids_.adopt(forked[i].pid, rs[i].argv.front());
      record(robots[i], forked[i].pid);
    } else if (error.empty()) {
      error = "the agents' fork server (pid " + std::to_string(srv.server()) + "): robot " + std::to_string(robots[i]) +
              ": " + forked[i].error;
    }
  }
  if (!error.empty()) throw std::runtime_error(error);
}

std::optional<int> AgentFleet::robot_of(pid_t pid) const {
  const auto it = robot_.find(pid);
  if (it == robot_.end()) return std::nullopt;
  return it->second;
}

pid_t AgentFleet::pid_of(int robot) const {
  const auto it = pid_.find(robot);
  return it == pid_.end() ? 0 : it->second;
}

std::vector<pid_t> AgentFleet::pids() const {
  std::vector<pid_t> out;
  for (const auto& [robot, pid] : pid_) out.push_back(pid);
  return out;
}

}  // namespace swarm::launcher
