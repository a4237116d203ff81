#include "launcher/hosts.hpp"
#include "common/run_folder.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "common/number_text.hpp"
#include "launcher/agents.hpp"
#include "scenario/scenario.hpp"
#include "scenario/yaml_input.hpp"
#include "launcher/ids.hpp"

namespace swarm::launcher::hosts {
namespace {

namespace fs = std::filesystem;

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  std::function<void(YAML::Node)> flow = [&](YAML::Node x) {
    if (!x.IsSequence() && !x.IsMap()) return;
    x.SetStyle(YAML::EmitterStyle::Flow);
    for (auto it = x.begin(); it != x.end(); ++it) flow(x.IsMap() ? YAML::Node(it->second) : YAML::Node(*it));
  };
  YAML::Node c = YAML::Clone(n);
  flow(c);
  YAML::Emitter e;
  e << c;
  std::string s = e.c_str();
  for (char& ch : s) {
    if (ch == '\n' || ch == '\r') ch = ' ';  // one line, always
  }
  return s;
}

[[noreturn]] void bad(const std::string& path, const std::string& key, const std::string& value, const std::string& why) {
  throw HostsError(path + ": key '" + key + "': value '" + value + "': " + why);
}

std::string get_string(const YAML::Node& n, const std::string& path, const std::string& key) {
  if (!n.IsScalar() || n.Scalar().empty()) bad(path, key, scalar_text(n), "not a non-empty string");
  return n.Scalar();
}

int get_count(const YAML::Node& n, const std::string& path, const std::string& key, int min, int max) {
  const std::string v = scalar_text(n);
  if (!n.IsScalar()) bad(path, key, v, "not an integer");
  std::size_t used = 0;
  long long x = 0;
  try {
    x = std::stoll(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != v.size()) bad(path, key, v, "not an integer");
  if (x < min || x > max) bad(path, key, v, "out of range " + std::to_string(min) + ".." + std::to_string(max));
  return static_cast<int>(x);
}

double get_weight(const YAML::Node& n, const std::string& path, const std::string& key) {
  const std::string v = scalar_text(n);
  if (!n.IsScalar()) bad(path, key, v, "not a number");
  const auto x = number_from_text(v);
  if (!x || !std::isfinite(*x)) bad(path, key, v, "not a number");
  if (*x < 0) bad(path, key, v, "negative");
  return *x;
}

bool good_name(const std::string& s) {
  if (s.empty() || s.size() > 64 || s[0] == '.' || s[0] == '-') return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
  });
}

}  // namespace

HostsFile parse_hosts(const std::string& text, const std::string& path, const std::string& default_swarm) {
  YAML::Node root;
  try {
    // The one checked path of every YAML input: no complex or duplicate keys, one document, bounded.
    root = scenario::parse_yaml(text, path, "(file)");
  } catch (const scenario::ScenarioError& e) {
    throw HostsError(e.what());
  }
  if (!root.IsMap()) bad(path, "(file)", root.IsNull() ? "" : scalar_text(root), "not a map with a 'hosts' list");
  HostsFile f;
  f.path = path;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key != "hosts" && key != "world" && key != "ssh_config") {
      bad(path, key, scalar_text(kv.second), "unknown key (known: hosts, world, ssh_config)");
    }
  }
  if (root["ssh_config"]) {
    f.ssh_config = get_string(root["ssh_config"], path, "ssh_config");
    if (fs::path(f.ssh_config).is_relative()) {
      f.ssh_config = (fs::path(path).parent_path() / f.ssh_config).lexically_normal().string();
    }
  }
  if (const YAML::Node w = root["world"]) {
    if (!w.IsMap()) bad(path, "world", scalar_text(w), "not a map (address, agents, weight)");
    for (const auto& kv : w) {
      const std::string key = kv.first.as<std::string>();
      const std::string full = "world." + key;
      if (key == "address") {
        f.world_address = get_string(kv.second, path, full);
        if (!is_ipv4(f.world_address)) bad(path, full, f.world_address, "not an IPv4 address");
      } else if (key == "agents") {
        f.world_agents = get_count(kv.second, path, full, 0, 1000000);
      } else if (key == "weight") {
        f.world_weight = get_weight(kv.second, path, full);
      } else {
        bad(path, full, scalar_text(kv.second), "unknown key (known: address, agents, weight)");
      }
    }
    if (f.world_agents && f.world_weight) bad(path, "world.weight", scalar_text(w["weight"]), "give agents or weight, not both");
  }
  const YAML::Node list = root["hosts"];
  if (!list) bad(path, "hosts", "", "missing: a list of hosts");
  if (!list.IsSequence() || list.size() == 0) bad(path, "hosts", scalar_text(list), "not a non-empty list of hosts");
  std::set<std::string> names, addresses;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    const std::string at = "hosts[" + std::to_string(i) + "]";
    if (!n.IsMap()) bad(path, at, scalar_text(n), "not a map (address, ssh, user, port, swarm, dir, agents, weight, name)");
    Host h;
    h.swarm = default_swarm;
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      const std::string full = at + "." + key;
      if (key == "name") {
        h.name = get_string(kv.second, path, full);
        if (!good_name(h.name)) bad(path, full, h.name, "not a name of letters, digits, '.', '_', '-'");
      } else if (key == "address") {
        h.address = get_string(kv.second, path, full);
        if (!is_ipv4(h.address)) bad(path, full, h.address, "not an IPv4 address");
      } else if (key == "ssh") {
        h.ssh = get_string(kv.second, path, full);
        if (h.ssh[0] == '-' || h.ssh.find_first_of(" \t\n'\"") != std::string::npos) {
          bad(path, full, h.ssh, "not an SSH destination");
        }
      } else if (key == "user") {
        h.user = get_string(kv.second, path, full);
        if (h.user[0] == '-' || h.user.find_first_of(" \t\n'\"@") != std::string::npos) bad(path, full, h.user, "not a user name");
      } else if (key == "port") {
        h.port = get_count(kv.second, path, full, 1, 65535);
      } else if (key == "swarm") {
        h.swarm = get_string(kv.second, path, full);
        if (fs::path(h.swarm).filename() != "swarm") bad(path, full, h.swarm, "not the path of a swarm executable (.../swarm)");
      } else if (key == "dir") {
        h.dir = get_string(kv.second, path, full);
      } else if (key == "agents") {
        h.agents = get_count(kv.second, path, full, 0, 1000000);
      } else if (key == "weight") {
        h.weight = get_weight(kv.second, path, full);
      } else {
        bad(path, full, scalar_text(kv.second),
            "unknown key (known: name, address, ssh, user, port, swarm, dir, agents, weight)");
      }
    }
    if (h.address.empty()) bad(path, at + ".address", "", "missing: the host's IPv4 address for DDS");
    if (h.agents && h.weight) bad(path, at + ".weight", scalar_text(n["weight"]), "give agents or weight, not both");
    if (h.name.empty()) h.name = h.address;
    if (h.ssh.empty()) h.ssh = h.address;
    if (!addresses.insert(h.address).second) bad(path, at + ".address", h.address, "an address given twice");
    if (!names.insert(h.name).second) bad(path, at + ".name", h.name, "a name given twice");
    if (!f.world_address.empty() && h.address == f.world_address) {
      bad(path, at + ".address", h.address, "the world's own address (world.address)");
    }
    f.hosts.push_back(std::move(h));
  }
  return f;
}

HostsFile load_hosts(const std::string& path, const std::string& default_swarm) {
  std::string text;
  try {
    // A regular file of bounded size only (not /dev/zero, not a FIFO).
    text = scenario::read_input_file(path, "(file)");
  } catch (const scenario::ScenarioError& e) {
    throw HostsError(e.what());
  }
  return parse_hosts(text, path, default_swarm);
}

Split split_ids(const HostsFile& f, int robots) {
  // Slot 0 is the world's host, slot k + 1 the k-th host.
  const std::size_t slots = f.hosts.size() + 1;
  std::vector<std::optional<int>> fixed(slots);
  std::vector<double> weight(slots, 0.0);
  fixed[0] = f.world_agents;
  weight[0] = f.world_weight.value_or(0.0);
  for (std::size_t k = 0; k < f.hosts.size(); ++k) {
    fixed[k + 1] = f.hosts[k].agents;
    if (!fixed[k + 1]) weight[k + 1] = f.hosts[k].weight.value_or(1.0);
  }
  long long taken = 0;
  for (const auto& c : fixed) taken += c.value_or(0);
  auto key_of = [&](std::size_t slot) {
    return slot == 0 ? std::string("world.agents") : "hosts[" + std::to_string(slot - 1) + "].agents";
  };
  if (taken > robots) {
    std::size_t last = 0;
    for (std::size_t s = 0; s < slots; ++s) {
      if (fixed[s]) last = s;
    }
    bad(f.path, key_of(last), std::to_string(*fixed[last]),
        "the agents counts sum to " + std::to_string(taken) + ", more than the run's " + std::to_string(robots) + " robots");
  }
  const int left = robots - static_cast<int>(taken);
  double total = 0.0;
  for (double w : weight) total += w;
  std::vector<int> count(slots, 0);
  for (std::size_t s = 0; s < slots; ++s) count[s] = fixed[s].value_or(0);
  if (left > 0) {
    if (total <= 0.0) {
      bad(f.path, "hosts", std::to_string(f.hosts.size()) + " hosts",
          "the agents counts sum to " + std::to_string(taken) + " of the run's " + std::to_string(robots) +
              " robots and no host has a weight for the rest");
    }
    // Largest remainder: floors first, then one more each to the largest fractions.
    std::vector<std::pair<double, std::size_t>> rest;
    int given = 0;
    for (std::size_t s = 0; s < slots; ++s) {
      if (weight[s] <= 0.0) continue;
      const double exact = left * weight[s] / total;
      const int fl = static_cast<int>(std::floor(exact));
      count[s] += fl;
      given += fl;
      rest.emplace_back(exact - fl, s);
    }
    std::stable_sort(rest.begin(), rest.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (std::size_t r = 0; given < left; ++r, ++given) ++count[rest[r % rest.size()].second];
  }
  Split out;
  out.host_ids.resize(f.hosts.size());
  int next = 0;
  for (std::size_t s = 0; s < slots; ++s) {
    auto& ids = s == 0 ? out.world_ids : out.host_ids[s - 1];
    for (int j = 0; j < count[s]; ++j) ids.push_back(next++);
  }
  return out;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

std::vector<std::string> ssh_argv(const HostsFile& f, const Host& h, const std::string& remote_command) {
  std::vector<std::string> a = {"ssh"};
  if (!f.ssh_config.empty()) {
    a.push_back("-F");
    a.push_back(f.ssh_config);
  }
  for (const char* o : {"BatchMode=yes", "ConnectTimeout=5", "ServerAliveInterval=5", "ServerAliveCountMax=3",
                        "LogLevel=ERROR"}) {
    a.push_back("-o");
    a.push_back(o);
  }
  a.push_back("-T");
  if (h.port > 0) {
    a.push_back("-p");
    a.push_back(std::to_string(h.port));
  }
  if (!h.user.empty()) {
    a.push_back("-l");
    a.push_back(h.user);
  }
  a.push_back("--");
  a.push_back(h.ssh);
  a.push_back(remote_command);
  return a;
}

std::string check_script(const Host& h, const std::string& world, int probe_port, const std::string& token) {
  std::ostringstream s;
  s << "S=" << shell_quote(h.swarm) << "; B=$(dirname \"$S\")\n"
    << "echo ready; read -r go; echo \"clock $(date +%s.%N)\"\n"
    << "if [ ! -x \"$S\" ] || [ ! -x \"$B/robot_agent\" ]; then echo nobin; exit 0; fi\n";
  // Both identities: which one counts is decided here meanwhile (whether this build has --version).
  s << "out=$(\"$S\" --version 2>/dev/null); rc=$?; printf '%s\\n' \"$out\" | sed 's/^/version: /'; echo \"version-rc $rc\"\n"
    << "sha256sum \"$S\" \"$B/robot_agent\" 2>/dev/null | sed 's/^/sum: /'\n";
  s << "if command -v bash >/dev/null 2>&1; then bash -c 'printf %s \"$1\" > \"/dev/udp/$2/$3\"' _ " << shell_quote(token)
    << " " << shell_quote(world) << " " << probe_port << " && echo probe-sent; else echo probe-nobash; fi\n"
    << "echo checked\n";
  return s.str();
}

CheckOutput parse_check_output(const std::string& out) {
  CheckOutput c;
  std::istringstream in(out);
  std::string versions;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == "ready") c.ready = true;
    else if (line.rfind("clock ", 0) == 0) {
      try {
        c.clock = std::stod(line.substr(6));
      } catch (const std::exception&) {
      }
    } else if (line == "nobin") c.no_binary = true;
    else if (line.rfind("version: ", 0) == 0) versions += (versions.empty() ? "" : "\n") + line.substr(9);
    else if (line.rfind("version-rc ", 0) == 0) c.version_rc = std::atoi(line.c_str() + 11);
    else if (line.rfind("sum: ", 0) == 0) {
      const auto h = parse_sums(line.substr(5));
      c.sums.insert(c.sums.end(), h.begin(), h.end());
    } else if (line == "probe-sent") c.probe_sent = true;
    else if (line == "probe-nobash") c.probe_nobash = true;
  }
  c.version = versions;
  return c;
}

std::vector<std::string> parse_sums(const std::string& out) {
  std::vector<std::string> v;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::string hash;
    if (ls >> hash && hash.size() == 64) v.push_back(hash);
  }
  return v;
}

std::string compare_build(BuildCheck how, const std::string& local_version, const std::vector<std::string>& local_sums,
                          const CheckOutput& remote) {
  if (remote.no_binary) return "no swarm and robot_agent executables there";
  if (how == BuildCheck::kVersion) {
    if (remote.version_rc != 0) return "its swarm has no --version (this one: '" + last_line(local_version) + "')";
    if (remote.version != local_version) {
      return "swarm --version there is '" + last_line(remote.version) + "', here '" + last_line(local_version) + "'";
    }
    return "";
  }
  if (remote.sums.size() != 2 || local_sums.size() != 2) return "cannot checksum swarm and robot_agent there";
  if (remote.sums[0] != local_sums[0]) return "its swarm binary differs (SHA-256 " + remote.sums[0].substr(0, 12) + ", here " + local_sums[0].substr(0, 12) + ")";
  if (remote.sums[1] != local_sums[1]) return "its robot_agent binary differs (SHA-256 " + remote.sums[1].substr(0, 12) + ", here " + local_sums[1].substr(0, 12) + ")";
  return "";
}

std::string remote_run_dir(const Host& h, const std::string& local_run_dir) {
  fs::path p = fs::path(local_run_dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  std::string name = p.filename().string();
  if (name.empty() || name == "." || name == "..") name = "run";
  std::string dir = h.dir;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  return dir + "/" + name;
}

std::vector<std::string> files_for(const std::vector<int>& ids, bool secured) {
  // dds/secret: the run's id and secret, without which the world refuses the host's agents (0600, over SSH).
  using run_folder::File;
  std::vector<std::string> f;
  for (const File k : {File::kScenario, File::kDistributed, File::kSecret}) f.emplace_back(run_folder::name(k));
  if (!secured) return f;
  for (const char* c : {"security/ca.cert.pem", "security/governance.p7s", "security/launcher.cert.pem",
                        "security/launcher.key.pem", "security/launcher.perm.p7s"}) {
    f.push_back(c);
  }
  for (int i : ids) {
    const std::string r = "security/robot-" + std::to_string(i);
    for (const char* ext : {".cert.pem", ".key.pem", ".perm.p7s"}) f.push_back(r + ext);
  }
  return f;
}

std::string agents_script(const Host& h, const std::string& remote_dir, const std::vector<int>& ids,
                          const std::string& world, const std::string& marker) {
  std::ostringstream s;
  s << "read -r cmd n || exit 0; [ \"$cmd\" = go ] || exit 0\n"
    << "S=" << shell_quote(h.swarm) << "; D=" << shell_quote(remote_dir) << "\n"
    << "umask 077; mkdir -p \"$D\" && cd \"$D\" || { echo \"swarm hosts: cannot create $D\" >&2; exit 3; }\n"
    << "rm -rf dds security logs scenario.yaml agent_exits\n"
    << "head -c \"$n\" | tar -x -f - || { echo \"swarm hosts: cannot unpack the run's files in $D\" >&2; exit 3; }\n"
    << "echo copied\n"
    // swarm agents reads stdin until it closes: the SSH session's end stops it.
    << "\"$S\" agents . --ids " << format_id_spec(ids) << " --host " << shell_quote(h.address) << " --world "
    << shell_quote(world) << " --stop-on-stdin-eof; rc=$?\n"
    << "echo " << shell_quote(marker) << "; cat logs/agents-*.log 2>/dev/null; exit $rc\n";
  return s.str();
}

std::string remote_sh(const std::string& script) { return "sh -c " + shell_quote(script); }

Offset clock_offset(double t0, double remote, double t1) {
  Offset o;
  o.offset = remote - 0.5 * (t0 + t1);
  o.error = 0.5 * (t1 - t0);
  return o;
}

std::string last_line(const std::string& text) {
  std::istringstream in(text);
  std::string last;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") != std::string::npos) last = line;
  }
  return last;
}

}  // namespace swarm::launcher::hosts
