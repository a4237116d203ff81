#include "placement/placement.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "launcher/agents.hpp"
#include "placement/slurm_nodes.hpp"
#include "scenario/scenario.hpp"

namespace swarm::placement {
namespace {

namespace fs = std::filesystem;
namespace hosts = launcher::hosts;

class Ssh : public Placement {
 public:
  explicit Ssh(hosts::HostsFile f) : file_(std::move(f)) {}
  std::string session_name() const override { return "SSH"; }
  std::vector<std::string> session(const Host& h, const std::string& script) const override {
    if (h.ssh == "local") return {"sh", "-c", script};
    return hosts::ssh_argv(file_, h, hosts::remote_sh(script));
  }
  std::string reason(int code, const std::string& err) const override {
    const std::string last = hosts::last_line(err);
    if (code == 255) {
      if (last.find("Permission denied") != std::string::npos) {
        return "cannot log in without a password (BatchMode, no prompts; give it a key or an agent): " + last;
      }
      if (last.find("Host key verification failed") != std::string::npos) {
        return "its host key is not known here (add it to known_hosts first): " + last;
      }
      return "cannot connect over SSH: " + (last.empty() ? std::string("ssh exited with 255") : last);
    }
    return "exited with code " + std::to_string(code) + (last.empty() ? std::string() : ": " + last);
  }
  std::string describe(const Host& h) const override {
    std::string s = "host " + h.name + " (" + (h.user.empty() ? "" : h.user + "@") + h.ssh;
    if (h.port > 0) s += " port " + std::to_string(h.port);
    return s + ")";
  }

 private:
  hosts::HostsFile file_;
};

class Slurm : public Placement {
 public:
  explicit Slurm(std::string job) : job_(std::move(job)) {}
  std::string session_name() const override { return "srun"; }
  std::vector<std::string> session(const Host& h, const std::string& script) const override {
    return srun_argv(job_, h.ssh, script);
  }
  std::string reason(int code, const std::string& err) const override {
    const std::string last = hosts::last_line(err);
    return "its srun step exited with code " + std::to_string(code) + (last.empty() ? std::string() : ": " + last);
  }
  std::string describe(const Host& h) const override { return "node " + h.name + " (" + h.address + ", job " + job_ + ")"; }

 private:
  std::string job_;
};

class Local : public Placement {
 public:
  std::string session_name() const override { return "sh"; }
  std::vector<std::string> session(const Host&, const std::string& script) const override { return {"sh", "-c", script}; }
  std::string reason(int code, const std::string& err) const override {
    const std::string last = hosts::last_line(err);
    return "exited with code " + std::to_string(code) + (last.empty() ? std::string() : ": " + last);
  }
  std::string describe(const Host& h) const override { return "host " + h.name + " (here)"; }
};

/// The IPv4 address `name` resolves to here ("" when none).
std::string ipv4_of(const std::string& name) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  if (getaddrinfo(name.c_str(), nullptr, &hints, &res) != 0 || res == nullptr) return "";
  char buf[INET_ADDRSTRLEN] = {0};
  const auto* a = reinterpret_cast<const sockaddr_in*>(res->ai_addr);
  inet_ntop(AF_INET, &a->sin_addr, buf, sizeof buf);
  freeaddrinfo(res);
  const std::string s = buf;
  return s.rfind("127.", 0) == 0 ? std::string() : s;
}

std::string short_name(const std::string& h) { return h.substr(0, h.find('.')); }

}  // namespace

std::unique_ptr<Placement> ssh_placement(const hosts::HostsFile& file) { return std::make_unique<Ssh>(file); }
std::unique_ptr<Placement> slurm_placement(const std::string& job) { return std::make_unique<Slurm>(job); }
std::unique_ptr<Placement> local_placement() { return std::make_unique<Local>(); }

int run_with_hosts(const launcher::RunOptions& opt, const std::string& hosts_file, bool allow_missing) {
  if (opt.distributed || !opt.host.empty() || !opt.local_ids.empty()) {
    std::cerr << "swarm: --hosts: value '" << hosts_file
              << "': not with --distributed, --host or --local-ids (the hosts file says where everything runs)\n";
    return 2;
  }
  hosts::HostsFile file;
  scenario::Scenario s;
  Plan plan;
  plan.source = hosts_file;
  try {
    file = hosts::load_hosts(hosts_file, launcher::tool_dir() + "/swarm");
    s = scenario::load(opt.scenario, opt.overrides);
    plan.split = hosts::split_ids(file, s.robots);
  } catch (const hosts::HostsError& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    return 2;
  } catch (const scenario::ScenarioError& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    return 2;
  }
  plan.world = file.world_address;
  if (plan.world.empty()) {
    plan.world = launcher::local_address_towards(file.hosts.front().address);
    if (plan.world.empty()) {
      std::cerr << "swarm: " << hosts_file << ": key 'world.address': value '': no route to " << file.hosts.front().address
                << " here; give world.address\n";
      return 2;
    }
  }
  if (!file.ssh_config.empty() && !fs::exists(file.ssh_config)) {
    std::cerr << "swarm: " << hosts_file << ": key 'ssh_config': value '" << file.ssh_config << "': no such file\n";
    return 2;
  }
  plan.hosts = file.hosts;
  return run_placed(opt, plan, *ssh_placement(file), allow_missing);
}

int run_with_slurm(const launcher::RunOptions& opt) {
  if (opt.distributed || !opt.host.empty() || !opt.local_ids.empty()) {
    std::cerr << "swarm: --slurm: not with --distributed, --host or --local-ids (the allocation says where everything runs)\n";
    return 2;
  }
  const char* job = std::getenv("SLURM_JOB_ID");
  const char* list = std::getenv("SLURM_JOB_NODELIST");
  if (job == nullptr || list == nullptr) {
    std::cerr << "swarm: --slurm: not inside a Slurm allocation (no SLURM_JOB_ID / SLURM_JOB_NODELIST): run it in an sbatch "
                 "script, or under salloc with srun\n";
    return 2;
  }
  Plan plan;
  plan.source = "the Slurm allocation " + std::string(job);
  std::vector<std::string> nodes;
  try {
    nodes = expand_nodelist(list);
  } catch (const NodeListError& e) {
    std::cerr << "swarm: --slurm: " << e.what() << "\n";
    return 2;
  }
  char buf[256] = {0};
  gethostname(buf, sizeof buf - 1);
  if (short_name(buf) != short_name(nodes.front())) {
    std::cerr << "swarm: --slurm: the world runs on the allocation's first node, " << nodes.front() << ", and this is "
              << buf << ": start swarm run there (an sbatch script runs there; under salloc: srun -N1 -n1 -w "
              << nodes.front() << " --overlap swarm run ... --slurm)\n";
    return 2;
  }
  std::vector<std::string> addresses;
  for (const auto& n : nodes) {
    const std::string a = ipv4_of(n);
    if (a.empty()) {
      std::cerr << "swarm: --slurm: node '" << n << "': no IPv4 address for it here (its name does not resolve)\n";
      return 2;
    }
    addresses.push_back(a);
  }
  plan.world = addresses.front();
  plan.hosts = slurm_hosts(nodes, addresses, job, launcher::tool_dir() + "/swarm");
  hosts::HostsFile f;
  f.path = plan.source;
  f.world_agents = 0;
  f.hosts = plan.hosts;
  try {
    const auto s = scenario::load(opt.scenario, opt.overrides);
    plan.split = hosts::split_ids(f, s.robots);
  } catch (const hosts::HostsError& e) {
    std::cerr << "swarm: --slurm: " << e.what() << "\n";
    return 2;
  } catch (const scenario::ScenarioError& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    return 2;
  }
  return run_placed(opt, plan, *slurm_placement(job), false);
}

}  // namespace swarm::placement
