#include "launcher/process.hpp"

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

namespace swarm::launcher {

void on_stop_signals(void (*handler)(int)) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
}

namespace {
std::atomic<int> g_stop_signal{0};
std::atomic<int> g_stop_signals{0};
void record(int sig) {
  g_stop_signal = sig;
  ++g_stop_signals;
}
}  // namespace

void record_stop_signals() { on_stop_signals(record); }
int stop_signal() { return g_stop_signal; }
int stop_signals() { return g_stop_signals; }

Children::~Children() {
  if (!running_.empty()) stop_all(0.5);
}

pid_t Children::spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                      const std::string& log, int nice, bool hold_sigterm) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // Child: die with the launcher, whatever kills it; keep Ctrl-C for the launcher to handle.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    setpgid(0, group_);
    ::signal(SIGINT, SIG_IGN);
    if (hold_sigterm) {
      sigset_t term;
      sigemptyset(&term);
      sigaddset(&term, SIGTERM);
      sigprocmask(SIG_BLOCK, &term, nullptr);
    }
    if (nice != 0) setpriority(PRIO_PROCESS, 0, getpriority(PRIO_PROCESS, 0) + nice);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) {
      dup2(devnull, STDIN_FILENO);
      close(devnull);
    }
    for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
    execv(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, group_);
  if (group_ == 0) group_ = pid;
  running_[pid] = argv[0];
  return pid;
}

std::vector<Exit> Children::reap() {
  std::vector<Exit> out;
  for (;;) {
    int status = 0;
    rusage ru{};
    const pid_t pid = wait4(-1, &status, WNOHANG, &ru);
    if (pid <= 0) break;
    if (!running_.erase(pid)) continue;
    Exit e;
    e.pid = pid;
    e.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
              static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e6;
    e.max_rss_kb = ru.ru_maxrss;
    if (WIFEXITED(status)) {
      e.code = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
      e.signaled = true;
      e.signal = WTERMSIG(status);
      e.code = 128 + e.signal;
    }
    out.push_back(e);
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

}  // namespace swarm::launcher
