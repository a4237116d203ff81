#include "placement/slurm_nodes.hpp"

#include <cctype>

namespace swarm::placement {
namespace {

/// "1-3,07" inside brackets -> the numbers as text, padded as written.
std::vector<std::string> expand_range(const std::string& inner, const std::string& list) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at <= inner.size()) {
    const auto comma = inner.find(',', at);
    const std::string part = inner.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    const auto dash = part.find('-');
    const std::string a = part.substr(0, dash), b = dash == std::string::npos ? a : part.substr(dash + 1);
    auto digits = [](const std::string& s) {
      if (s.empty()) return false;
      for (char c : s) {
        if (!std::isdigit(static_cast<unsigned char>(c))) return false;
      }
      return true;
    };
    if (!digits(a) || !digits(b) || a.size() > 9 || b.size() > 9) {
      throw NodeListError("SLURM_JOB_NODELIST: value '" + list + "': bad range '" + part + "'");
    }
    const long lo = std::stol(a), hi = std::stol(b);
    if (hi < lo || hi - lo > 100000) throw NodeListError("SLURM_JOB_NODELIST: value '" + list + "': bad range '" + part + "'");
    for (long i = lo; i <= hi; ++i) {
      std::string n = std::to_string(i);
      if (n.size() < a.size()) n.insert(0, a.size() - n.size(), '0');
      out.push_back(n);
    }
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return out;
}

/// One name with bracket groups ("rack[1-2]n[1-3]") -> every name.
std::vector<std::string> expand_name(const std::string& name, const std::string& list) {
  std::vector<std::string> out = {""};
  std::size_t at = 0;
  while (at < name.size()) {
    const auto open = name.find('[', at);
    const std::string lit = name.substr(at, open == std::string::npos ? std::string::npos : open - at);
    for (auto& o : out) o += lit;
    if (open == std::string::npos) break;
    const auto close = name.find(']', open);
    if (close == std::string::npos) throw NodeListError("SLURM_JOB_NODELIST: value '" + list + "': '[' without ']'");
    std::vector<std::string> next;
    for (const auto& o : out) {
      for (const auto& n : expand_range(name.substr(open + 1, close - open - 1), list)) next.push_back(o + n);
    }
    out = std::move(next);
    at = close + 1;
  }
  return out;
}

}  // namespace

std::vector<std::string> expand_nodelist(const std::string& list) {
  std::vector<std::string> nodes;
  std::string cur;
  int depth = 0;
  auto flush = [&] {
    if (cur.empty()) throw NodeListError("SLURM_JOB_NODELIST: value '" + list + "': an empty name");
    for (auto& n : expand_name(cur, list)) nodes.push_back(n);
    cur.clear();
  };
  for (char c : list) {
    if (c == '[') ++depth;
    if (c == ']') --depth;
    if (depth < 0) throw NodeListError("SLURM_JOB_NODELIST: value '" + list + "': ']' without '['");
    if (c == ',' && depth == 0) {
      flush();
    } else if (!std::isspace(static_cast<unsigned char>(c))) {
      cur += c;
    }
  }
  if (depth != 0) throw NodeListError("SLURM_JOB_NODELIST: value '" + list + "': '[' without ']'");
  flush();
  return nodes;
}

std::vector<launcher::hosts::Host> slurm_hosts(const std::vector<std::string>& nodes,
                                               const std::vector<std::string>& addresses, const std::string& job,
                                               const std::string& swarm_path) {
  std::vector<launcher::hosts::Host> hs;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    launcher::hosts::Host h;
    h.name = nodes[k];
    h.address = k < addresses.size() ? addresses[k] : "";
    h.ssh = nodes[k];
    h.swarm = swarm_path;
    h.dir = "/tmp/swarm-slurm-" + job + "-" + nodes[k];
    h.weight = 1.0;
    hs.push_back(h);
  }
  return hs;
}

std::vector<std::string> srun_argv(const std::string& job, const std::string& node, const std::string& script) {
  return {"srun", "--jobid=" + job, "--nodes=1", "--ntasks=1", "--nodelist=" + node, "--overlap", "--quiet",
          "--kill-on-bad-exit=1", "--job-name=swarm-agents", "sh", "-c", script};
}

}  // namespace swarm::placement
