#include "process/fork_server.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <algorithm>

extern char** environ;

namespace swarm::process {

namespace {

constexpr std::string_view kMagic = "swarm-fork-1";
constexpr std::size_t kMaxMessage = 1 << 20;

void put(std::string& out, std::string_view field) {
  out += std::to_string(field.size());
  out += ':';
  out += field;
  out += ',';
}
void put(std::string& out, long long v) { put(out, std::to_string(v)); }

struct Reader {
  std::string_view in;
  bool ok = true;
  std::string_view field() {
    const auto colon = in.find(':');
    std::size_t n = 0;
    if (!ok || colon == std::string_view::npos || colon == 0 ||
        std::from_chars(in.data(), in.data() + colon, n).ptr != in.data() + colon || n > in.size() - colon - 2 ||
        in[colon + 1 + n] != ',') {
      ok = false;
      return {};
    }
    const std::string_view f = in.substr(colon + 1, n);
    in.remove_prefix(colon + n + 2);
    return f;
  }
  template <class T>
  T number() {
    const auto f = field();
    T v{};
    if (!ok || f.empty() || std::from_chars(f.data(), f.data() + f.size(), v).ptr != f.data() + f.size()) ok = false;
    return v;
  }
  std::vector<std::string> list() {
    const auto n = number<std::size_t>();
    std::vector<std::string> out;
    if (!ok || n > in.size()) {
      ok = false;
      return out;
    }
    for (std::size_t i = 0; i < n && ok; ++i) out.emplace_back(field());
    return out;
  }
};

std::uint64_t bit(int sig) { return std::uint64_t{1} << (sig - 1); }

[[noreturn]] void die(const char* what) {
  // The child's own stderr (its log, once redirected): one line, then 127 as a failed exec.
  const int e = errno;
  dprintf(STDERR_FILENO, "fork server child: %s: %s\n", what, std::strerror(e));
  _exit(127);
}

int thread_count() {
  int n = 0;
  if (DIR* d = opendir("/proc/self/task")) {
    while (const dirent* e = readdir(d)) n += e->d_name[0] != '.';
    closedir(d);
  }
  return n;
}

bool send_all(int fd, const std::string& m) {
  ssize_t n;
  do {
    n = send(fd, m.data(), m.size(), MSG_NOSIGNAL);
  } while (n < 0 && errno == EINTR);
  return n == static_cast<ssize_t>(m.size());
}

/// In the forked child, once its parent (the fork server's intermediate) has
/// handed it to the reaper: everything an exec from the reaper would have given it.
void become(const ForkRequest& r, char* title, std::size_t title_size, int fd, std::uint64_t tag) {
  // The intermediate exits right after the fork; until the reaper has adopted
  // us a death signal would fire at the intermediate's exit.
  for (int i = 0; getppid() != r.reaper; ++i) {
    if (i > 200000) {  // about 10 s: the reaper is no subreaper, or it died
      errno = ESRCH;
      die("not adopted by the requester");
    }
    const timespec pause{0, 50000};
    nanosleep(&pause, nullptr);
  }
  prctl(PR_SET_PDEATHSIG, r.death_signal);
  if (getppid() != r.reaper) _exit(127);  // the requester died in between
  // The answer, now that the requester may wait for this PID: from here on its child.
  if (!send_all(fd, "pid " + std::to_string(getpid()) + " " + std::to_string(tag))) _exit(127);
  setpgid(0, r.group);
  for (int sig = 1; sig < NSIG; ++sig) {
    if (sig == SIGKILL || sig == SIGSTOP) continue;
    struct sigaction sa {};
    sa.sa_handler = sig <= 64 && (r.ignored & bit(sig)) ? SIG_IGN : SIG_DFL;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, nullptr);  // fails harmlessly for the C library's own signals
  }
  setpriority(PRIO_PROCESS, 0, r.niceness);
  if (!r.cwd.empty() && chdir(r.cwd.c_str()) != 0) die(("chdir " + r.cwd).c_str());
  if (!r.log.empty()) {
    const int logfd = open(r.log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (logfd >= 0) {
      dup2(logfd, STDOUT_FILENO);
      dup2(logfd, STDERR_FILENO);
    }
  }
  const int null = open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (null >= 0) dup2(null, STDIN_FILENO);
  // Close-on-exec means nothing without an exec: every other descriptor goes
  // (the server's socket, the log's own descriptor, whatever the server inherited).
  close_range(3, ~0U, 0);
  // The environment: exactly the requester's (the strings live as long as the child).
  static std::vector<char*> env;
  env.clear();
  for (const auto& e : r.env) env.push_back(const_cast<char*>(e.c_str()));
  env.push_back(nullptr);
  environ = env.data();
  // The command line, where /proc/PID/cmdline reads it: our argv area.
  if (title != nullptr && title_size > 0) {
    std::memset(title, 0, title_size);
    std::size_t at = 0;
    for (const auto& a : r.argv) {
      if (at + a.size() + 1 > title_size) break;
      std::memcpy(title + at, a.c_str(), a.size() + 1);
      at += a.size() + 1;
    }
  }
  sigset_t mask;
  sigemptyset(&mask);
  for (int sig = 1; sig <= 64 && sig < NSIG; ++sig) {
    if (r.blocked & bit(sig)) sigaddset(&mask, sig);
  }
  sigprocmask(SIG_SETMASK, &mask, nullptr);
}


}  // namespace

bool operator==(const ForkRequest& a, const ForkRequest& b) {
  return a.argv == b.argv && a.env == b.env && a.cwd == b.cwd && a.log == b.log && a.niceness == b.niceness &&
         a.reaper == b.reaper && a.group == b.group && a.death_signal == b.death_signal && a.blocked == b.blocked &&
         a.ignored == b.ignored;
}

ForkRequest request_for(const Spawn& s) {
  ForkRequest r;
  r.argv = s.argv;
  // putenv's semantics: an extra K=V replaces the inherited K.
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) r.env.emplace_back(*e);
  for (const auto& x : s.env) {
    const auto key = x.substr(0, x.find('=') + 1);
    bool replaced = false;
    for (auto& e : r.env) {
      if (e.compare(0, key.size(), key) == 0) {
        e = x;
        replaced = true;
        break;
      }
    }
    if (!replaced) r.env.push_back(x);
  }
  char cwd[4096];
  if (getcwd(cwd, sizeof cwd) != nullptr) r.cwd = cwd;
  r.log = s.log;
  errno = 0;
  r.niceness = getpriority(PRIO_PROCESS, 0) + s.nice;
  r.reaper = getpid();
  r.group = s.group;
  r.death_signal = s.death_signal;
  sigset_t now;
  pthread_sigmask(SIG_SETMASK, nullptr, &now);
  for (int sig = 1; sig <= 64 && sig < NSIG; ++sig) {
    if (sig == SIGKILL || sig == SIGSTOP) continue;
    if (sigismember(&now, sig) == 1) r.blocked |= bit(sig);
    struct sigaction sa {};
    // An exec keeps ignored signals ignored and puts handled ones back to their default.
    if (sigaction(sig, nullptr, &sa) == 0 && sa.sa_handler == SIG_IGN) r.ignored |= bit(sig);
  }
  if (s.default_signals) {
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) r.ignored &= ~bit(sig);
  }
  if (s.ignore_sigint) r.ignored |= bit(SIGINT);
  if (s.hold_sigterm) r.blocked |= bit(SIGTERM);
  return r;
}

std::string encode(const ForkRequest& r, std::uint64_t tag) {
  std::string out;
  put(out, kMagic);
  put(out, std::to_string(tag));
  put(out, static_cast<long long>(r.argv.size()));
  for (const auto& a : r.argv) put(out, a);
  put(out, static_cast<long long>(r.env.size()));
  for (const auto& e : r.env) put(out, e);
  put(out, r.cwd);
  put(out, r.log);
  put(out, r.niceness);
  put(out, r.reaper);
  put(out, r.group);
  put(out, r.death_signal);
  put(out, std::to_string(r.blocked));
  put(out, std::to_string(r.ignored));
  return out;
}

std::optional<ForkRequest> decode(std::string_view message, std::uint64_t* tag) {
  Reader in{message};
  ForkRequest r;
  if (in.field() != kMagic) return std::nullopt;
  const auto t = in.number<std::uint64_t>();
  if (tag != nullptr) *tag = t;
  r.argv = in.list();
  r.env = in.list();
  r.cwd = std::string(in.field());
  r.log = std::string(in.field());
  r.niceness = in.number<int>();
  r.reaper = in.number<pid_t>();
  r.group = in.number<pid_t>();
  r.death_signal = in.number<int>();
  r.blocked = in.number<std::uint64_t>();
  r.ignored = in.number<std::uint64_t>();
  if (!in.ok || !in.in.empty() || r.argv.empty() || r.reaper <= 0 || r.death_signal < 0 || r.death_signal >= NSIG) {
    return std::nullopt;
  }
  return r;
}

ForkClient::ForkClient(int fd, pid_t server, std::string name) : fd_(fd), server_(server), name_(std::move(name)) {}

ForkClient::~ForkClient() {
  if (fd_ >= 0) close(fd_);
}

pid_t ForkClient::fork(const ForkRequest& r, double timeout_s) {
  const auto f = fork_all({r}, timeout_s, 1).at(0);
  if (f.pid <= 0) throw std::runtime_error(name_ + " (pid " + std::to_string(server_) + "): " + f.error);
  return f.pid;
}

std::vector<ForkClient::Forked> ForkClient::fork_all(const std::vector<ForkRequest>& rs, double timeout_s,
                                                     std::size_t window) {
  const std::string who = name_ + " (pid " + std::to_string(server_) + ")";
  std::vector<Forked> out(rs.size());
  // Tags of this call: first + i for request i (an answer of an earlier, failed call is dropped).
  const std::uint64_t first = next_tag_;
  next_tag_ += rs.size();
  std::size_t sent = 0, answered = 0;
  window = std::max<std::size_t>(1, window);
  while (answered < rs.size()) {
    while (sent < rs.size() && sent - answered < window) {
      if (!send_all(fd_, encode(rs[sent], first + sent))) throw std::runtime_error(who + " is gone: " + std::strerror(errno));
      ++sent;
    }
    pollfd p{fd_, POLLIN, 0};
    int ready;
    do {
      ready = poll(&p, 1, static_cast<int>(timeout_s * 1000));
    } while (ready < 0 && errno == EINTR);
    if (ready == 0) throw std::runtime_error(who + " did not answer within " + std::to_string(static_cast<int>(timeout_s)) + " s");
    char buf[512];
    ssize_t n;
    do {
      n = recv(fd_, buf, sizeof buf - 1, 0);
    } while (n < 0 && errno == EINTR);
    if (n <= 0) throw std::runtime_error(who + " is gone: it closed its socket without an answer (see its log)");
    // "pid PID TAG" (from the child) or "error TAG WHY" (from the server).
    std::istringstream in(std::string(buf, static_cast<std::size_t>(n)));
    std::string kind;
    std::uint64_t tag = 0;
    long long pid = 0;
    in >> kind;
    if (kind == "pid") in >> pid >> tag;
    else in >> tag;
    if (!in || tag < first || tag >= first + rs.size() || (kind != "pid" && kind != "error")) continue;
    auto& f = out[tag - first];
    if (f.pid != 0 || !f.error.empty()) continue;  // answered already
    if (kind == "pid" && pid > 0) {
      f.pid = static_cast<pid_t>(pid);
    } else {
      std::string why;
      std::getline(in >> std::ws, why);
      f.error = kind == "pid" ? "a bad answer" : why;
    }
    ++answered;
  }
  return out;
}

std::pair<int, int> fork_socket() {
  int sv[2];
  if (socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, sv) != 0) {
    throw std::runtime_error(std::string("socketpair: ") + std::strerror(errno));
  }
  return {sv[0], sv[1]};
}

void become_subreaper() {
  if (prctl(PR_SET_CHILD_SUBREAPER, 1) != 0) {
    throw std::runtime_error(std::string("prctl(PR_SET_CHILD_SUBREAPER): ") + std::strerror(errno));
  }
}

int serve_forks(int fd, char* title, std::size_t title_size,
                const std::function<int(std::vector<std::string>& argv)>& run) {
  if (const int n = thread_count(); n != 1) {
    std::fprintf(stderr, "fork server: %d threads before its first fork; it must have one (a fork copies only the caller)\n", n);
    return 1;
  }
  // The middle processes are the kernel's to reap: no zombie, no wait here.
  struct sigaction chld {};
  chld.sa_handler = SIG_IGN;
  sigemptyset(&chld.sa_mask);
  sigaction(SIGCHLD, &chld, nullptr);
  std::vector<char> buf(kMaxMessage);
  for (;;) {
    ssize_t n;
    do {
      n = recv(fd, buf.data(), buf.size(), 0);
    } while (n < 0 && errno == EINTR);
    if (n == 0) return 0;
    if (n < 0) {
      std::fprintf(stderr, "fork server: recv: %s\n", std::strerror(errno));
      return 1;
    }
    std::uint64_t tag = 0;
    auto r = decode(std::string_view(buf.data(), static_cast<std::size_t>(n)), &tag);
    if (!r) {
      if (!send_all(fd, "error " + std::to_string(tag) + " a malformed request")) return 1;
      continue;
    }
    std::fflush(nullptr);  // nothing buffered is written twice
    const pid_t mid = ::fork();
    if (mid == 0) {
      // The middle process: forks the child and exits, so that the child is
      // orphaned to the requester (a subreaper).
      const pid_t kid = ::fork();
      if (kid == 0) {
        // The child answers for itself, once adopted, then leaves the server's socket (become closes it).
        become(*r, title, title_size, fd, tag);
        std::exit(run(r->argv));
      }
      if (kid < 0) (void)send_all(fd, "error " + std::to_string(tag) + " fork: " + std::strerror(errno));
      _exit(0);
    }
    if (mid < 0 && !send_all(fd, "error " + std::to_string(tag) + " fork: " + std::strerror(errno))) return 1;
  }
}

}  // namespace swarm::process
