#include "placement/placement.hpp"
#include "common/run_folder.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include "dds/agent_exits.hpp"
#include "launcher/agents.hpp"
#include "launcher/hosts.hpp"
#include "launcher/ids.hpp"
#include "process/children.hpp"
#include "launcher/security.hpp"
#include "launcher/run.hpp"
#include "placement/slurm_nodes.hpp"
#include "process/process.hpp"
#include "scenario/scenario.hpp"

namespace swarm::placement {
namespace {

using namespace launcher;  // RunOptions, tool_dir, the stop signals, ids
namespace hosts = launcher::hosts;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double epoch_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string random_hex(int bytes) {
  std::random_device rd;
  std::string out;
  char buf[4];
  for (int i = 0; i < bytes; ++i) {
    std::snprintf(buf, sizeof buf, "%02x", rd() & 0xff);
    out += buf;
  }
  return out;
}

/// A child process with its stdin, stdout and stderr on pipes, in a process
/// group of its own (a Ctrl-C reaches it only through the launcher), killed
/// when the launcher dies.
class Session {
 public:
  Session(const std::vector<std::string>& argv, const std::string& input, bool keep_stdin_open) : pending_(input) {
    int in[2], to[2], te[2];
    if (pipe2(in, O_CLOEXEC) != 0 || pipe2(to, O_CLOEXEC) != 0 || pipe2(te, O_CLOEXEC) != 0) {
      throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    }
    process::Spawn sp;
    sp.argv = argv;
    sp.in_fd = in[0];
    sp.out_fd = to[1];
    sp.err_fd = te[1];
    sp.search_path = true;
    sp.default_signals = true;  // SIGPIPE back to its default
    pid_ = process::spawn(sp);
    close(in[0]);
    close(to[1]);
    close(te[1]);
    in_ = in[1];
    out_ = to[0];
    err_ = te[0];
    for (int fd : {in_, out_, err_}) fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
    close_after_input_ = !keep_stdin_open;
    pump();
  }
  ~Session() {
    if (!done_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    for (int fd : {in_, out_, err_}) {
      if (fd >= 0) close(fd);
    }
  }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Writes what is pending, reads what arrived, reaps the process; returns true once it has exited.
  bool pump() {
    while (in_ >= 0 && !pending_.empty()) {
      const ssize_t n = ::write(in_, pending_.data(), pending_.size());
      if (n > 0) pending_.erase(0, static_cast<std::size_t>(n));
      else if (n < 0 && errno == EINTR) continue;
      else if (n < 0 && errno == EAGAIN) break;
      else {
        close_stdin();
        break;
      }
    }
    if (in_ >= 0 && pending_.empty() && close_after_input_) close_stdin();
    drain(out_, out);
    drain(err_, err);
    if (!done_) {
      int st = 0;
      const pid_t r = waitpid(pid_, &st, WNOHANG);
      if (r == pid_) {
        done_ = true;
        code_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
    }
    if (done_) {
      drain(out_, out);
      drain(err_, err);
    }
    return done_;
  }
  void send(const std::string& text) {
    pending_ += text;
    pump();
  }
  void close_stdin() {
    if (in_ >= 0) close(in_);
    in_ = -1;
  }
  bool stdin_open() const { return in_ >= 0; }
  void signal(int sig) {
    if (!done_) kill(pid_, sig);
  }
  bool done() const { return done_; }
  int code() const { return code_; }
  pid_t pid() const { return pid_; }
  /// Waits (pumping) until it exits or `timeout_s` passes.
  bool wait(double timeout_s) {
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    while (!pump()) {
      if (Clock::now() > until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }
  std::string out, err;

 private:
  static void drain(int fd, std::string& into) {
    if (fd < 0) return;
    char buf[65536];
    for (;;) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n > 0) into.append(buf, static_cast<std::size_t>(n));
      else if (n < 0 && errno == EINTR) continue;
      else break;
    }
  }
  pid_t pid_ = 0;
  int in_ = -1, out_ = -1, err_ = -1;
  std::string pending_;
  bool close_after_input_ = true;
  bool done_ = false;
  int code_ = -1;
};

/// Runs a short local command; its stdout (empty, with code -1, on timeout).
struct Captured {
  int code = -1;
  std::string out, err;
};
Captured capture(const std::vector<std::string>& argv, double timeout_s) {
  Session s(argv, "", false);
  Captured c;
  if (s.wait(timeout_s)) c.code = s.code();
  c.out = s.out;
  c.err = s.err;
  return c;
}

/// A UDP socket on the world's address, on a port the OS picks, for the probes.
struct ProbeSocket {
  int fd = -1;
  int port = 0;
  explicit ProbeSocket(const std::string& addr) {
    fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = 0;
    if (fd < 0 || inet_pton(AF_INET, addr.c_str(), &a.sin_addr) != 1 ||
        bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      if (fd >= 0) close(fd);
      fd = -1;
      return;
    }
    socklen_t len = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
  }
  ~ProbeSocket() {
    if (fd >= 0) close(fd);
  }
  /// Every datagram that arrived since the last call.
  std::vector<std::string> take() {
    std::vector<std::string> got;
    char buf[256];
    for (;;) {
      const ssize_t n = recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      got.emplace_back(buf, static_cast<std::size_t>(n));
    }
    return got;
  }
};

std::string default_run_dir() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return "runs/" + std::string(buf) + "-" + std::to_string(getpid());
}

std::string fmt(double x, const char* f = "%.2f") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

/// The `swarm run --distributed` command line of this run, with the world's ids here.
std::vector<std::string> child_argv(const RunOptions& opt, const std::string& self, const std::string& dir,
                                    const std::string& world, const std::vector<int>& local_ids) {
  std::vector<std::string> a = {self, "run"};
  if (opt.scenario) a.push_back(*opt.scenario);
  for (const auto& o : opt.overrides) {
    a.push_back("--set");
    a.push_back(o);
  }
  a.insert(a.end(), {"--out", dir});
  if (opt.force) a.push_back("--force");
  if (opt.lease_s > 0) a.insert(a.end(), {"--lease", std::to_string(opt.lease_s)});
  if (opt.shard_size > 0) a.insert(a.end(), {"--shard-size", std::to_string(opt.shard_size)});
  a.insert(a.end(), {"--realtime-delivery", opt.realtime_delivery, "--agent-nice", std::to_string(opt.agent_nice),
                     "--monitor-nice", std::to_string(opt.monitor_nice), "--cpu-latency", opt.cpu_latency});
  if (opt.security) a.insert(a.end(), {"--security", *opt.security ? "on" : "off"});
  if (opt.startup_timeout_s > 0) a.insert(a.end(), {"--startup-timeout", std::to_string(opt.startup_timeout_s)});
  a.insert(a.end(), {"--distributed", "--host", world, "--quiet"});
  if (!local_ids.empty()) a.insert(a.end(), {"--local-ids", format_id_spec(local_ids)});
  return a;
}

struct HostState {
  hosts::Host host;
  std::vector<int> ids;
  std::string phase = "checking";
  // Checks.
  std::unique_ptr<Session> check;
  std::string token;
  bool go_sent = false;
  double t0 = 0.0, t1 = 0.0;
  bool probe_arrived = false;
  std::optional<hosts::Offset> offset;
  std::string failure;        ///< why it is missing (empty: fine)
  // The agents session.
  std::unique_ptr<Session> agents;
  std::string remote_dir;
  std::string marker;
  double t_started = 0.0;     ///< seconds from launch until its agents were being started
  bool lost_reported = false;
  std::optional<int> exit_code;
};

}  // namespace

void stop_on_stdin_eof() {
  std::thread([] {
    char buf[256];
    for (;;) {
      const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
      if (n == 0 || (n < 0 && errno != EINTR)) break;
    }
    ::kill(getpid(), SIGTERM);
  }).detach();
}

namespace {

constexpr int kGoOn = -1;               ///< a step's "no exit code yet: go on"
constexpr double kCheckTimeout = 20.0;  // ssh's ConnectTimeout is 5 s

/// One `swarm run --hosts` run's state, from the hosts file to the outcome.
struct HostsRun {
  HostsRun(const RunOptions& o, const Plan& p, const Placement& placement, bool am)
      : opt(o), plan(p), pl(placement), hosts_file(p.source), allow_missing(am), t_launch(Clock::now()) {}

  const RunOptions& opt;
  const Plan& plan;
  const Placement& pl;
  const std::string& hosts_file;
  const bool allow_missing;
  const Clock::time_point t_launch;
  std::string self;
  scenario::Scenario s;
  hosts::Split split;
  std::string world;
  std::vector<HostState> hs;
  std::string dir;
  bool tty = false;
  std::unique_ptr<ProbeSocket> probe;
  hosts::BuildCheck how = hosts::BuildCheck::kVersion;
  std::string local_version;
  std::vector<std::string> local_sums;
  std::ostringstream check_log;
  double t_checked = 0.0;
  pid_t child = -1;
  std::optional<int> child_code;
  int forwarded = 0;
  std::ofstream hosts_log;
  bool failed_start = false;
  std::string fail_line;
  bool started = false;
  bool stopping = false;

  int load();
  int open_sessions();
  void run_checks();
  int judge_checks();
  int start_world();
  void copy_and_start();
  void supervise();
  void supervise_host(HostState& h);
  void stop_and_fetch();
  void fetch_log(HostState& h, Clock::time_point t_end);
  void write_records();
  int outcome();

  static bool checked(const HostState& h) { return h.check->out.find("checked\n") != std::string::npos; }
  void progress(const std::string& tail) {
    if (!tty) return;
    std::string line = "\r[swarm]";
    for (const auto& h : hs) line += " " + h.host.name + ": " + h.phase;
    std::fprintf(stderr, "%s  %s  %.1f s   ", line.c_str(), tail.c_str(), since(t_launch));
    std::fflush(stderr);
  }
  void take_probes() {
    for (const auto& d : probe->take()) {
      for (auto& h : hs) {
        if (d == h.token) h.probe_arrived = true;
      }
    }
  }
  bool reap_child() {
    if (child_code) return true;
    int st = 0;
    if (waitpid(child, &st, WNOHANG) == child) child_code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return child_code.has_value();
  }
  void forward_signals() {
    while (forwarded < process::stop_count()) {
      ++forwarded;
      if (!child_code) kill(child, process::stop_requested() == SIGHUP ? SIGTERM : process::stop_requested());
    }
  }
  // Robots of a missing host: lost at step 0 (the world reads agent_exits at start-up).
  void report_lost(HostState& h, int code) {
    if (h.lost_reported) return;
    h.lost_reported = true;
    for (int id : h.ids) wire::report_agent_exit(dir, {id, 0, code});
  }
  void stop_remote() {
    for (auto& h : hs) {
      if (h.agents) h.agents->close_stdin();  // the session's stdin closes: swarm agents there stops
    }
  }
};

/// The scenario checked; the hosts given robots.
int HostsRun::load() {
  self = tool_dir() + "/swarm";
  try {
    s = scenario::load(opt.scenario, opt.overrides);
  } catch (const scenario::ScenarioError& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    return 2;
  }
  split = plan.split;
  world = plan.world;
  for (std::size_t k = 0; k < plan.hosts.size(); ++k) {
    if (split.host_ids[k].empty()) continue;  // a host given no robots is not contacted
    HostState h;
    h.host = plan.hosts[k];
    h.ids = split.host_ids[k];
    hs.push_back(std::move(h));
  }
  dir = opt.out ? *opt.out : default_run_dir();
  tty = isatty(STDERR_FILENO) && !opt.quiet;
  return kGoOn;
}

/// The probe socket, one SSH session per host, and this build's identity.
int HostsRun::open_sessions() {
  // --- Checks, every host at once: same build, UDP reaches the world's address, clock offset.
  probe = std::make_unique<ProbeSocket>(world);
  if (probe->fd < 0) {
    std::cerr << "swarm: " << hosts_file << ": key 'world.address': value '" << world << "': not an address of this host\n";
    return 2;
  }
  // One SSH session per host for everything: the checks, then (on "go N") the
  // copy and swarm agents, so that a host costs one SSH handshake.
  for (auto& h : hs) {
    h.token = "swarm-probe-" + random_hex(8);
    h.remote_dir = hosts::remote_run_dir(h.host, dir);
    h.marker = "swarm-hosts-log-" + random_hex(8);
    const std::string script = hosts::check_script(h.host, world, probe->port, h.token) +
                               hosts::agents_script(h.host, h.remote_dir, h.ids, world, h.marker);
    h.check = std::make_unique<Session>(pl.session(h.host, script), "", true);
  }
  // This build's identity, while the sessions connect.
  const std::string local_version_out = [&] {
    const Captured c = capture({self, "--version"}, 10.0);
    return c.code == 0 && !hosts::last_line(c.out).empty() ? c.out : std::string();
  }();
  how = local_version_out.empty() ? hosts::BuildCheck::kChecksum : hosts::BuildCheck::kVersion;
  local_version = local_version_out;
  while (!local_version.empty() && local_version.back() == '\n') local_version.pop_back();
  if (how == hosts::BuildCheck::kChecksum) {
    local_sums = hosts::parse_sums(capture({"sha256sum", self, tool_dir() + "/robot_agent"}, 30.0).out);
    if (local_sums.size() != 2) {
      std::cerr << "swarm: cannot checksum " << self << " and robot_agent here (sha256sum)\n";
      return 1;
    }
  }
  return kGoOn;
}

/// Every host's check session pumped until all answered (or the timeout, or a stop), then the late probes.
void HostsRun::run_checks() {
  for (;;) {
    bool all = true;
    for (auto& h : hs) {
      const bool ended = h.check->pump();
      if (!h.go_sent && h.check->out.find("ready\n") != std::string::npos) {
        h.t0 = epoch_now();
        h.check->send("go\n");
        h.go_sent = true;
      }
      if (h.go_sent && h.t1 == 0.0 && h.check->out.find("clock ") != std::string::npos &&
          h.check->out.find('\n', h.check->out.find("clock ")) != std::string::npos) {
        h.t1 = epoch_now();
      }
      if (!ended && !checked(h)) all = false;
    }
    take_probes();
    if (all || process::stop_requested() != 0 || since(t_launch) > kCheckTimeout) break;
    progress("");
    // While a clock answer is due, poll closely: its arrival time is half of the offset's estimate.
    bool clock_due = false;
    for (const auto& h : hs) clock_due = clock_due || (h.go_sent && h.t1 == 0.0 && !h.check->done());
    std::this_thread::sleep_for(clock_due ? std::chrono::microseconds(200) : std::chrono::microseconds(5000));
  }
  // A probe sent just before its session ended may still be on the way.
  for (int i = 0; i < 50; ++i) {
    bool waiting = false;
    for (auto& h : hs) {
      if (checked(h) && !h.probe_arrived && hosts::parse_check_output(h.check->out).probe_sent) waiting = true;
    }
    take_probes();
    if (!waiting) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

/// Each host's verdict (and the check log); a stop, another build or (unless allowed) a missing host ends here.
int HostsRun::judge_checks() {
  if (process::stop_requested() != 0) {
    if (tty) std::fprintf(stderr, "\n");
    std::cerr << "swarm: interrupted while checking the hosts; nothing started\n";
    return 130;
  }
  std::string mismatch;
  for (auto& h : hs) {
    const auto c = hosts::parse_check_output(h.check->out);
    if (!h.check->done() && !checked(h)) {
      h.failure = "no answer over " + pl.session_name() + " within " + fmt(kCheckTimeout, "%.0f") + " s";
    } else if (!checked(h) && h.check->code() != 0) {
      h.failure = pl.reason(h.check->code(), h.check->err);
    } else if (!c.ready || !c.clock) {
      h.failure = "the check printed nothing useful: " + hosts::last_line(h.check->out + "\n" + h.check->err);
    } else {
      h.offset = hosts::clock_offset(h.t0, *c.clock, h.t1);
      const std::string why = hosts::compare_build(how, local_version, local_sums, c);
      if (!why.empty()) {
        if (mismatch.empty()) mismatch = pl.describe(h.host) + ": not the same build as here (" + why + ")";
        h.failure = "not the same build: " + why;
      } else if (c.probe_nobash) {
        check_log << h.host.name << ": UDP probe skipped (no bash there)\n";
      } else if (!h.probe_arrived) {
        h.failure = "UDP from there to the world's address " + world + " (port " + std::to_string(probe->port) +
                    ") does not arrive: a firewall, or the wrong world.address";
      }
    }
    check_log << h.host.name << ": " << (h.failure.empty() ? "checks passed" : h.failure);
    if (h.offset) check_log << "; clock offset " << fmt(h.offset->offset, "%+.4f") << " s +- " << fmt(h.offset->error, "%.4f") << " s";
    check_log << "\n";
    if (!h.failure.empty()) {
      h.phase = "missing";
      h.check.reset();  // its ssh ends: the session there ends with it
    }
  }
  if (!mismatch.empty()) {
    if (tty) std::fprintf(stderr, "\n");
    std::cerr << "swarm: " << mismatch << "\n";
    return 2;
  }
  for (const auto& h : hs) {
    if (!h.failure.empty() && !allow_missing) {
      if (tty) std::fprintf(stderr, "\n");
      std::cerr << "swarm: " << pl.describe(h.host) << ": " << h.failure << "; nothing started\n";
      return 1;
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  std::cerr << "swarm: " << hs.size() << " hosts checked: build compared by "
            << (how == hosts::BuildCheck::kVersion ? "swarm --version" : "SHA-256 of swarm and robot_agent (this build has no --version)")
            << ", UDP to the world's address " << world << " probed; lockstep needs no synchronised clocks\n";
  return kGoOn;
}

/// The world (and the world's host's agents) here: swarm run --distributed, as a child; waits for its
/// distributed.json (the child's code if it ended first).
int HostsRun::start_world() {
  t_checked = since(t_launch);
  const fs::path info_path = run_folder::path(dir, run_folder::File::kDistributed);
  const auto spawned = fs::file_time_type::clock::now();
  // Dies (gracefully: it ends the run) with this launcher; Ctrl-C reaches it through this launcher only.
  process::Spawn sp;
  sp.argv = child_argv(opt, self, dir, world, split.world_ids);
  sp.death_signal = SIGTERM;
  sp.null_stdin = false;
  sp.default_signals = true;
  try {
    child = process::spawn(sp);
  } catch (const std::exception& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    return 1;
  }
  // The run's distributed.json (this run's: written after the child started).
  bool have_info = false;
  while (!have_info) {
    forward_signals();
    std::error_code ec;
    if (fs::exists(info_path, ec) && fs::last_write_time(info_path, ec) >= spawned) {
      try {
        read_distributed(info_path.string());
        have_info = true;
        break;
      } catch (const std::exception&) {
      }
    }
    if (reap_child()) {
      // Bad input or a held folder: the child said why.
      return *child_code;
    }
    for (auto& h : hs) h.phase = h.failure.empty() ? "waiting for the world" : "missing";
    progress("");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return kGoOn;
}

/// Copy each host its files and start its agents, in its SSH session.
void HostsRun::copy_and_start() {
  const bool secured = security::run_secured(dir);
  auto log_path = run_folder::path(dir, run_folder::File::kHostsLog);
  hosts_log.open(log_path, std::ios::app);
  hosts_log << check_log.str() << "checks done at " << fmt(t_checked) << " s, the world's distributed.json at "
            << fmt(since(t_launch)) << " s\n";
  for (auto& h : hs) {
    if (!h.failure.empty()) {
      report_lost(h, 255);
      continue;
    }
    const auto files = hosts::files_for(h.ids, secured);
    std::vector<std::string> tar = {"tar", "-c", "-f", "-", "-C", dir};
    tar.insert(tar.end(), files.begin(), files.end());
    const Captured t = capture(tar, 60.0);
    if (t.code != 0) {
      h.failure = "cannot pack its files here: " + hosts::last_line(t.err);
      fail_line = pl.describe(h.host) + ": " + h.failure;
      failed_start = true;
      break;
    }
    h.agents = std::move(h.check);
    h.agents->send("go " + std::to_string(t.out.size()) + "\n" + t.out);
    h.phase = "copying";
  }
}

/// One host's agents session during the run: its phases, and its end.
void HostsRun::supervise_host(HostState& h) {
  const bool ended = h.agents->pump();
  if (h.phase == "copying" && h.agents->out.find("copied\n") != std::string::npos) {
    h.phase = "starting";
    h.t_started = since(t_launch);
    hosts_log << h.host.name << ": files copied at " << fmt(h.t_started) << " s\n";
  }
  if (h.phase == "starting" && h.agents->err.find("swarm agents: ") != std::string::npos) {
    h.phase = "agents up";
    hosts_log << h.host.name << ": swarm agents started at " << fmt(since(t_launch)) << " s\n";
  }
  if (started && h.phase == "agents up") {
    h.phase = "running";
    hosts_log << h.host.name << ": running (the world's first step) at " << fmt(since(t_launch)) << " s\n";
  }
  if (ended && !h.exit_code) {
    h.exit_code = h.agents->code();
    hosts_log << h.host.name << ": the " + pl.session_name() + " session ended with code " << *h.exit_code << " at "
              << fmt(since(t_launch)) << " s\n";
    if (!started && !stopping && *h.exit_code != 0) {
      const std::string why = pl.reason(*h.exit_code, h.agents->err);
      if (allow_missing) {
        h.failure = why;
        h.phase = "missing";
        report_lost(h, *h.exit_code);
      } else {
        fail_line = pl.describe(h.host) + ": its agents did not start: " + why;
        failed_start = true;
      }
    } else if (h.phase != "missing") {
      h.phase = "ended";
    }
  }
}

/// The run: per-host start-up on the progress line; a host that fails before the start is fatal (or lost).
void HostsRun::supervise() {
  auto last_print = Clock::now() - std::chrono::seconds(1);
  while (!reap_child()) {
    forward_signals();
    if (process::stop_requested() != 0 && !stopping) {
      stopping = true;
      stop_remote();
    }
    if (failed_start && !stopping) {
      stopping = true;
      kill(child, SIGTERM);
      stop_remote();
    }
    if (!started) started = run_folder::read_progress(dir).has_value();
    for (auto& h : hs) {
      if (h.agents) supervise_host(h);
    }
    if (tty && Clock::now() - last_print > std::chrono::milliseconds(200)) {
      last_print = Clock::now();
      if (const auto pr = run_folder::read_progress(dir)) {
        const long long step = pr->step, steps = pr->steps;
        const int alive = pr->alive;
        progress("step " + std::to_string(step) + "/" + std::to_string(steps) + " (" +
                 fmt(100.0 * static_cast<double>(step) / static_cast<double>(std::max(1LL, steps)), "%.0f") +
                 "%)  alive " + std::to_string(alive) + "/" + std::to_string(s.robots));
      } else {
        progress("starting " + std::to_string(s.robots) + " agents");
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (tty) std::fprintf(stderr, "\n");
}

/// One host's session ended (killed if it does not) and its log brought home.
void HostsRun::fetch_log(HostState& h, Clock::time_point t_end) {
  if (!h.agents->wait(std::max(0.5, 20.0 - since(t_end)))) {
    // Killing the local ssh ends the session: the remote side sees its stdin close.
    h.agents->signal(SIGKILL);
    h.agents->wait(5.0);
    hosts_log << h.host.name << ": the " + pl.session_name() + " session did not end within 20 s; killed\n";
  }
  h.exit_code = h.agents->code();
  hosts_log << h.host.name << ": the " + pl.session_name() + " session ended with code " << *h.exit_code << " at " << fmt(since(t_launch))
            << " s (the run's end: " << fmt(std::chrono::duration<double>(t_end - t_launch).count()) << " s)\n";
  const std::string& out = h.agents->out;
  const auto at = out.find(h.marker + "\n");
  const fs::path agents_log = run_folder::path(dir, run_folder::File::kLogs) / ("agents-" + h.host.name + ".log");
  {
    // What swarm agents said there, then its agents' log.
    std::ofstream log(agents_log);
    log << "# swarm agents on " << pl.describe(h.host) << ", robots " << format_id_spec(h.ids) << ", in "
        << h.remote_dir << " (exit " << h.agents->code() << ")\n"
        << h.agents->err << out.substr(0, at == std::string::npos ? out.size() : at);
    if (at != std::string::npos) log << "# the agents' log\n" << out.substr(at + h.marker.size() + 1);
  }
  hosts_log << h.host.name << ": " << hosts::last_line(out.substr(0, at == std::string::npos ? out.size() : at)) << "\n"
            << h.host.name << " stderr: " << h.agents->err;
  if (!h.agents->err.empty() && h.agents->err.back() != '\n') hosts_log << "\n";
}

/// The end: every remote session ends (its agents stop with it), each host's log comes home.
void HostsRun::stop_and_fetch() {
  const auto t_end = Clock::now();
  if (!stopping) {
    // A run that ended by itself told its agents to stop: give them a moment to exit on their own.
    for (auto& h : hs) {
      if (h.agents) h.agents->wait(std::max(0.0, 5.0 - since(t_end)));
    }
  }
  stop_remote();
  for (auto& h : hs) {
    if (h.agents) fetch_log(h, t_end);
  }
  hosts_log.close();
}

/// hosts.json: the plan and what each host did; a realtime run's host clock offsets in events.csv.
void HostsRun::write_records() {
  nlohmann::json j;
  j["hosts_file"] = hosts_file;
  j["world"] = {{"address", world}, {"ids", format_id_spec(split.world_ids)}};
  j["build_check"] = how == hosts::BuildCheck::kVersion ? "version" : "checksum";
  j["hosts"] = nlohmann::json::array();
  for (const auto& h : hs) {
    nlohmann::json e = {{"name", h.host.name},        {"address", h.host.address}, {pl.session_name() == "srun" ? "node" : "ssh", h.host.ssh},
                        {"ids", format_id_spec(h.ids)}, {"remote_dir", h.remote_dir},
                        {"agents_started_s", h.t_started}};
    if (h.offset) e["clock_offset_s"] = h.offset->offset, e["clock_offset_error_s"] = h.offset->error;
    if (!h.failure.empty()) e["missing"] = h.failure;
    if (h.exit_code) e["exit_code"] = *h.exit_code;
    j["hosts"].push_back(e);
  }
  std::ofstream(run_folder::path(dir, run_folder::File::kHosts)) << j.dump(2) << "\n";
  if (s.mode == scenario::Mode::kRealtime) {
    // A realtime run's world keeps time on its own clock; each host's offset from it, for the record.
    std::ofstream ev(run_folder::path(dir, run_folder::File::kEvents), std::ios::app);
    for (const auto& h : hs) {
      if (!h.offset) continue;
      ev << "0,host_clock_offset,-1,\"host " << h.host.name << " (" << h.host.address << "): "
         << fmt(h.offset->offset, "%+.4f") << " s +- " << fmt(h.offset->error, "%.4f") << " s\"\n";
    }
  }
}

int HostsRun::outcome() {
  if (failed_start) {
    std::cerr << "swarm: " << fail_line << "; everything stopped\n";
    return 1;
  }
  for (const auto& h : hs) {
    if (!h.failure.empty()) std::cerr << "swarm: " << pl.describe(h.host) << ": missing, its robots " << format_id_spec(h.ids) << " lost at step 0: " << h.failure << "\n";
  }
  return *child_code;
}

}  // namespace

int run_placed(const RunOptions& opt, const Plan& plan, const Placement& placement, bool allow_missing) {
  HostsRun r(opt, plan, placement, allow_missing);
  if (const int code = r.load(); code != kGoOn) return code;
  ::signal(SIGPIPE, SIG_IGN);
  setenv("SWARM_HOSTS_FILE", plan.source.c_str(), 1);  // the child run: the hosts are taken care of
  process::record_stop_signals();
  if (const int code = r.open_sessions(); code != kGoOn) return code;
  r.run_checks();
  if (const int code = r.judge_checks(); code != kGoOn) return code;
  if (const int code = r.start_world(); code != kGoOn) return code;
  r.copy_and_start();
  r.supervise();
  r.stop_and_fetch();
  r.write_records();
  return r.outcome();
}

}  // namespace swarm::placement
