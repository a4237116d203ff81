#include "sweep/pool.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace swarm::sweep {
namespace {

std::atomic<int> g_stop{0};
void on_stop(int sig) { g_stop = sig; }

int exit_code(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

}  // namespace

void catch_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
}

int stop_requested() { return g_stop; }

Pool::~Pool() {
  if (!pids_.empty()) stop_all(30.0);
}

pid_t Pool::spawn(const std::vector<std::string>& argv, const std::string& log) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // A `swarm run` stops its own processes on SIGTERM: let it, if the sweep dies.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    setpgid(0, 0);
    struct sigaction sa {};
    sa.sa_handler = SIG_DFL;
    sigemptyset(&sa.sa_mask);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
    }
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, STDIN_FILENO);
    execv(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, pid);
  pids_.push_back(pid);
  return pid;
}

std::vector<ChildExit> Pool::reap() {
  std::vector<ChildExit> out;
  for (auto it = pids_.begin(); it != pids_.end();) {
    int status = 0;
    const pid_t r = waitpid(*it, &status, WNOHANG);
    if (r == *it) {
      out.push_back({*it, exit_code(status)});
      it = pids_.erase(it);
    } else if (r < 0 && errno == ECHILD) {
      out.push_back({*it, 1});
      it = pids_.erase(it);
    } else {
      ++it;
    }
  }
  return out;
}

void Pool::stop_all(double grace_s) {
  for (pid_t p : pids_) kill(p, SIGTERM);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (!pids_.empty() && std::chrono::steady_clock::now() < until) {
    reap();
    if (!pids_.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (pid_t p : pids_) kill(p, SIGKILL);
  for (pid_t p : pids_) {
    int status = 0;
    waitpid(p, &status, 0);
  }
  pids_.clear();
}

}  // namespace swarm::sweep
