#include "harness.hpp"

#include "common/csv.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace swarm::test {
namespace fs = std::filesystem;

std::string bin_dir() { return SWARM_BIN_DIR; }

std::string fresh_dir(const std::string& name) {
  const fs::path p = fs::path(SWARM_TEST_TMP) / (name + "-" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

pid_t start_swarm(const std::vector<std::string>& args, const std::string& dir, bool one_core) {
  return start_program(bin_dir() + "/swarm", args, dir, one_core);
}

pid_t start_program(const std::string& exe, const std::vector<std::string>& args, const std::string& dir,
                    bool one_core) {
  std::vector<std::string> argv{exe};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargs;
  for (auto& a : argv) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  const std::string out = dir + "/launcher.out", err = dir + "/launcher.err";
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, 1);
    dup2(e, 2);
    if (one_core) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(0, &set);
      sched_setaffinity(0, sizeof set, &set);
    }
    execv(cargs[0], cargs.data());
    _exit(127);
  }
  return pid;
}

int wait_swarm(pid_t pid, double timeout_s) {
  int status = 0;
  const bool done = eventually([&] { return waitpid(pid, &status, WNOHANG) == pid; }, timeout_s);
  if (!done) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

CpuLoad::CpuLoad(int processes) {
  for (int i = 0; i < processes; ++i) {
    const pid_t pid = fork();
    if (pid == 0) {
      volatile unsigned long x = 0;
      for (;;) x = x + 1;
    }
    if (pid > 0) pids_.push_back(pid);
  }
}

CpuLoad::~CpuLoad() {
  for (pid_t p : pids_) kill(p, SIGKILL);
  for (pid_t p : pids_) waitpid(p, nullptr, 0);
}

Result run_swarm(const std::vector<std::string>& args, double timeout_s, bool one_core) {
  return run_program(bin_dir() + "/swarm", args, timeout_s, one_core);
}

Result run_program(const std::string& exe, const std::vector<std::string>& args, double timeout_s, bool one_core) {
  const std::string dir = fresh_dir("launcher-io");
  const pid_t pid = start_program(exe, args, dir, one_core);
  Result r;
  r.code = wait_swarm(pid, timeout_s);
  if (r.code == -1) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  r.out = read_file(dir + "/launcher.out");
  r.err = read_file(dir + "/launcher.err");
  return r;
}

int Csv::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

Csv read_csv(const std::string& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  if (std::getline(in, line)) csv.header = swarm::csv::split_row(line);
  while (std::getline(in, line)) {
    if (!line.empty()) csv.rows.push_back(swarm::csv::split_row(line));
  }
  return csv;
}

std::vector<Event> events_of(const std::string& dir) {
  std::vector<Event> out;
  for (const auto& r : read_csv(dir + "/events.csv").rows) {
    if (r.size() != 4) continue;
    out.push_back(Event{std::stoll(r[0]), r[1], std::stoi(r[2]), r[3]});
  }
  return out;
}

std::vector<Event> find(const std::vector<Event>& es, const std::string& kind, int robot) {
  std::vector<Event> out;
  for (const auto& e : es) {
    if (e.kind == kind && (robot == -2 || e.robot == robot)) out.push_back(e);
  }
  return out;
}

/// The process of robot `id` of the run in `run_dir` (0 if none).
pid_t robot_agent_pid(const std::string& run_dir, int id) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd = read_file(e.path().string() + "/cmdline");
    for (char& c : cmd) c = c == '\0' ? ' ' : c;
    if (cmd.find("robot_agent ") != std::string::npos && cmd.find(run_dir) != std::string::npos &&
        cmd.find(" --id " + std::to_string(id) + " ") != std::string::npos) {
      return static_cast<pid_t>(std::stol(name));
    }
  }
  return 0;
}

std::vector<int> udp_ports_of(pid_t pid) {
  std::set<std::string> inodes;
  std::error_code ec;
  for (const auto& fd : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    const std::string link = fs::read_symlink(fd.path(), ec).string();
    if (link.rfind("socket:[", 0) == 0) inodes.insert(link.substr(8, link.size() - 9));
  }
  std::vector<int> ports;
  std::istringstream udp(read_file("/proc/net/udp"));
  std::string line;
  std::getline(udp, line);
  while (std::getline(udp, line)) {
    std::istringstream f(line);
    std::string sl, local, remote, st, queues, tr, retr, uid, timeout, inode;
    f >> sl >> local >> remote >> st >> queues >> tr >> retr >> uid >> timeout >> inode;
    if (inodes.count(inode)) ports.push_back(std::stoi(local.substr(local.find(':') + 1), nullptr, 16));
  }
  return ports;
}

std::vector<pid_t> processes_with(const std::string& needle) {
  std::vector<pid_t> out;
  DIR* d = opendir("/proc");
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    const pid_t pid = static_cast<pid_t>(std::atoi(e->d_name));
    if (pid <= 0 || pid == getpid()) continue;
    std::string cmd = read_file("/proc/" + std::string(e->d_name) + "/cmdline");
    for (auto& c : cmd) {
      if (c == '\0') c = ' ';
    }
    // A zombie has an empty command line and is not running anything.
    if (cmd.find(needle) != std::string::npos) out.push_back(pid);
  }
  closedir(d);
  return out;
}

}  // namespace swarm::test
