#include "process/children.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace swarm::process {

Children::~Children() {
  if (!running_.empty()) stop_all(0.5);
}

pid_t Children::spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                      const std::string& log, int nice, bool hold_sigterm) {
  return spawn(prepare(argv, env, log, nice, hold_sigterm));
}

Spawn Children::prepare(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                        const std::string& log, int nice, bool hold_sigterm) const {
  // Die with the launcher, whatever kills it; keep Ctrl-C for the launcher to handle.
  Spawn s;
  s.argv = argv;
  s.env = env;
  s.log = log;
  s.nice = nice;
  s.hold_sigterm = hold_sigterm;
  s.death_signal = SIGKILL;
  s.group = group_;
  s.ignore_sigint = true;
  return s;
}

pid_t Children::spawn(const Spawn& s) {
  const pid_t pid = process::spawn(s);
  if (group_ == 0) group_ = pid;
  running_[pid] = s.argv.at(0);
  return pid;
}

void Children::adopt(pid_t pid, const std::string& name) {
  if (group_ == 0) group_ = pid;
  running_[pid] = name;
}

std::vector<Exit> Children::reap() {
  std::vector<Exit> out;
  while (auto e = process::reap(-1)) {
    if (running_.erase(e->pid)) out.push_back(*e);
  }
  return out;
}

void Children::signal(pid_t pid, int sig) {
  if (running_.count(pid)) kill(pid, sig);
}

void Children::signal_all(int sig) {
  for (const auto& [pid, name] : running_) kill(pid, sig);
}

std::vector<Exit> Children::wait_for(const std::vector<pid_t>& pids, double timeout_s) {
  std::vector<Exit> out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    for (const auto& e : reap()) out.push_back(e);
    bool any = false;
    for (pid_t p : pids) any = any || running(p);
    if (!any || std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return out;
}

std::vector<Exit> Children::stop_all(double grace_s) {
  std::vector<pid_t> pids;
  for (const auto& [pid, name] : running_) pids.push_back(pid);
  signal_all(SIGTERM);
  auto out = wait_for(pids, grace_s);
  if (!running_.empty()) {
    signal_all(SIGKILL);
    for (const auto& e : wait_for(pids, 10.0)) out.push_back(e);
  }
  return out;
}

double cpu_s_so_far(pid_t pid) {
  // Each thread's time on a CPU in ns (/proc/PID/task/TID/schedstat, first field):
  // /proc/PID/stat's utime and stime come in clock ticks (10 ms), too coarse for a
  // process that costs tens of milliseconds to start.
  std::error_code ec;
  const std::string tasks = "/proc/" + std::to_string(pid) + "/task";
  unsigned long long ns = 0;
  for (const auto& t : std::filesystem::directory_iterator(tasks, ec)) {
    std::ifstream in(t.path() / "schedstat");
    unsigned long long v = 0;
    if (in >> v) ns += v;
  }
  return static_cast<double>(ns) / 1e9;
}

}  // namespace swarm::process
