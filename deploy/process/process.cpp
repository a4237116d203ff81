#include "process/process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace swarm::process {

pid_t spawn(const Spawn& s) {
  if (s.argv.empty()) throw std::runtime_error("spawn: no program");
  std::vector<char*> args;
  for (const auto& a : s.argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    prctl(PR_SET_PDEATHSIG, s.death_signal);
    if (getppid() != parent) _exit(127);
    setpgid(0, s.group);
    if (s.default_signals) {
      for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) ::signal(sig, SIG_DFL);
    }
    if (s.ignore_sigint) ::signal(SIGINT, SIG_IGN);
    if (s.hold_sigterm) {
      sigset_t term;
      sigemptyset(&term);
      sigaddset(&term, SIGTERM);
      sigprocmask(SIG_BLOCK, &term, nullptr);
    }
    if (s.nice != 0) setpriority(PRIO_PROCESS, 0, getpriority(PRIO_PROCESS, 0) + s.nice);
    if (!s.log.empty()) {
      const int fd = open(s.log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
      }
    }
    if (s.out_fd >= 0) dup2(s.out_fd, STDOUT_FILENO);
    if (s.err_fd >= 0) dup2(s.err_fd, STDERR_FILENO);
    if (s.in_fd >= 0) {
      dup2(s.in_fd, STDIN_FILENO);
    } else if (s.null_stdin) {
      const int null = open("/dev/null", O_RDONLY | O_CLOEXEC);
      if (null >= 0) dup2(null, STDIN_FILENO);
    }
    if (s.pass_fd >= 0) {
      if (s.pass_fd == 3) fcntl(3, F_SETFD, 0);
      else dup2(s.pass_fd, 3);
    }
    for (const auto& e : s.env) putenv(const_cast<char*>(e.c_str()));
    if (s.search_path) execvp(args[0], args.data());
    else execv(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, s.group == 0 ? pid : s.group);
  return pid;
}

std::optional<Exit> reap(pid_t pid, bool block) {
  int status = 0;
  rusage ru{};
  pid_t r;
  do {
    r = wait4(pid, &status, block ? 0 : WNOHANG, &ru);
  } while (r < 0 && errno == EINTR);
  if (r <= 0) return std::nullopt;
  Exit e;
  e.pid = r;
  e.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
            static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e6;
  e.max_rss_kb = ru.ru_maxrss;
  if (WIFEXITED(status)) {
    e.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    e.signaled = true;
    e.signal = WTERMSIG(status);
    e.code = 128 + e.signal;
  } else {
    e.code = 1;
  }
  return e;
}

Captured capture(const std::vector<std::string>& argv, double timeout_s) {
  Captured c;
  int out[2], err[2];
  if (pipe2(out, O_CLOEXEC) != 0) return c;
  if (pipe2(err, O_CLOEXEC) != 0) {
    close(out[0]);
    close(out[1]);
    return c;
  }
  Spawn s;
  s.argv = argv;
  s.out_fd = out[1];
  s.err_fd = err[1];
  s.search_path = true;
  s.default_signals = true;
  pid_t pid = -1;
  try {
    pid = spawn(s);
  } catch (const std::exception& e) {
    c.err = e.what();
  }
  close(out[1]);
  close(err[1]);
  if (pid < 0) {
    close(out[0]);
    close(err[0]);
    return c;
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  int open_fds = 2;
  bool killed = false;
  while (open_fds > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      kill(-pid, SIGKILL);
      killed = true;
      break;
    }
    if (poll(fds, 2, static_cast<int>(std::min<long long>(left, 200))) < 0 && errno != EINTR) break;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      char buf[65536];
      const ssize_t n = read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        (i == 0 ? c.out : c.err).append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds) {
    if (f.fd >= 0) close(f.fd);
  }
  const auto e = reap(pid, true);
  if (e && !killed) c.code = e->code;
  return c;
}

std::string find_program(const std::string& name) {
  if (name.empty()) return "";
  auto runnable = [](const std::string& p) { return access(p.c_str(), X_OK) == 0; };
  if (name.find('/') != std::string::npos) return runnable(name) ? name : "";
  const char* path = getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t at = 0;
  while (at <= dirs.size()) {
    const auto end = dirs.find(':', at);
    const std::string d = dirs.substr(at, end == std::string::npos ? std::string::npos : end - at);
    const std::string p = (d.empty() ? std::string(".") : d) + "/" + name;
    if (runnable(p)) return p;
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return "";
}

namespace {
std::atomic<int> g_stop{0};
std::atomic<int> g_stops{0};
void on_stop(int sig) {
  g_stop = sig;
  ++g_stops;
}
}  // namespace

void record_stop_signals(void (*handler)(int)) {
  struct sigaction sa {};
  sa.sa_handler = handler != nullptr ? handler : on_stop;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
}

int stop_requested() { return g_stop; }
int stop_count() { return g_stops; }

Pool::~Pool() {
  if (!pids_.empty()) stop_all(30.0);
}

pid_t Pool::spawn(const std::vector<std::string>& argv, const std::string& log) {
  Spawn s;
  s.argv = argv;
  s.log = log;
  s.death_signal = SIGTERM;
  s.default_signals = true;
  const pid_t pid = process::spawn(s);
  pids_.push_back(pid);
  return pid;
}

std::vector<Exit> Pool::reap() {
  std::vector<Exit> out;
  for (auto it = pids_.begin(); it != pids_.end();) {
    errno = 0;
    if (auto e = process::reap(*it)) {
      out.push_back(*e);
      it = pids_.erase(it);
    } else if (errno == ECHILD) {
      Exit gone;
      gone.pid = *it;
      gone.code = 1;
      out.push_back(gone);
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
  for (pid_t p : pids_) process::reap(p, true);
  pids_.clear();
}

}  // namespace swarm::process
