#include "sweep/slurm.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace swarm::sweep::slurm {

std::vector<std::vector<int>> chunks(int n, int size) {
  std::vector<std::vector<int>> out;
  if (size < 1) size = 1;
  for (int i = 0; i < n; ++i) {
    if (i % size == 0) out.emplace_back();
    out.back().push_back(i);
  }
  return out;
}

std::string array_spec(int tasks, std::optional<int> parallel) {
  std::string s = "0";
  if (tasks > 1) s.append("-").append(std::to_string(tasks - 1));
  if (parallel) s.append("%").append(std::to_string(*parallel));
  return s;
}

bool options_choose_cpus(const std::vector<std::string>& options) {
  static const std::vector<std::string> cpu = {"--cpus-per-task", "-c", "--exclusive", "--ntasks-per-node",
                                               "--mincpus", "--oversubscribe", "--cores-per-socket"};
  for (const auto& o : options) {
    for (const auto& c : cpu) {
      if (o == c || o.rfind(c + "=", 0) == 0) return true;
      if (c == "-c" && o.size() > 2 && o.rfind("-c", 0) == 0 && std::isdigit(static_cast<unsigned char>(o[2]))) return true;
    }
  }
  return false;
}

std::vector<std::string> sbatch_argv(const Submit& s) {
  std::vector<std::string> a = {"sbatch", "--parsable"};
  if (s.test_only) a.push_back("--test-only");
  a.insert(a.end(), {"--job-name=" + s.job_name, "--nodes=1", "--ntasks=1"});
  if (!options_choose_cpus(s.options)) a.push_back("--exclusive");
  a.push_back("--array=" + array_spec(s.tasks, s.parallel));
  a.push_back("--output=" + s.log_pattern);
  a.insert(a.end(), s.options.begin(), s.options.end());
  a.push_back(s.script);
  return a;
}

std::string last_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) last = line;
  }
  return last;
}

std::string parse_job_id(const std::string& out) {
  const std::string last = last_line(out);
  const std::string id = last.substr(0, last.find(';'));
  if (id.empty() || !std::all_of(id.begin(), id.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
    return "";
  }
  return id;
}

std::vector<int> array_indices(const std::string& field) {
  std::vector<int> out;
  const auto us = field.find('_');
  if (us == std::string::npos) return out;
  std::string rest = field.substr(us + 1);
  if (!rest.empty() && rest.front() == '[') {
    rest = rest.substr(1, rest.find(']') == std::string::npos ? std::string::npos : rest.find(']') - 1);
  }
  rest = rest.substr(0, rest.find('%'));
  std::istringstream in(rest);
  std::string part;
  while (std::getline(in, part, ',')) {
    try {
      const auto dash = part.find('-');
      if (dash == std::string::npos) {
        out.push_back(std::stoi(part));
      } else {
        const int a = std::stoi(part.substr(0, dash)), b = std::stoi(part.substr(dash + 1));
        for (int i = a; i <= b; ++i) out.push_back(i);
      }
    } catch (const std::exception&) {
    }
  }
  return out;
}

std::map<int, std::string> parse_squeue(const std::string& out) {
  std::map<int, std::string> m;
  std::istringstream in(out);
  std::string id, state;
  while (in >> id >> state) {
    for (int i : array_indices(id)) m[i] = state;
  }
  return m;
}

std::string end_line(const TaskEnd& e) {
  return "exit " + std::to_string(e.code) + " host " + e.host + " completed " + std::to_string(e.completed) + " failed " +
         std::to_string(e.failed) + " interrupted " + std::to_string(e.interrupted) + "\n";
}

std::optional<TaskEnd> parse_end(const std::string& text) {
  std::istringstream in(text);
  std::string k1, k2, k3, k4, k5;
  TaskEnd e;
  if (!(in >> k1 >> e.code >> k2 >> e.host >> k3 >> e.completed >> k4 >> e.failed >> k5 >> e.interrupted)) return std::nullopt;
  if (k1 != "exit" || k2 != "host" || k3 != "completed" || k4 != "failed" || k5 != "interrupted") return std::nullopt;
  return e;
}

}  // namespace swarm::sweep::slurm
