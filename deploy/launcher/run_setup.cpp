#include "launcher/run_setup.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "launcher/agents.hpp"
#include "launcher/ids.hpp"
#include "launcher/security.hpp"

namespace swarm::launcher {
namespace {

using Clock = std::chrono::steady_clock;

std::string default_run_dir() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return "runs/" + std::string(buf) + "-" + std::to_string(getpid());
}

/// The exclusive flock on DIR/launcher.lock; returns the descriptor, or -1 with `why` set.
int hold_run_dir(const fs::path& dir, std::string& why) {
  const std::string p = run_folder::path(dir, run_folder::File::kLauncherLock).string();
  const int fd = open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    why = "cannot create " + p;
    return -1;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {0};
    const ssize_t got = pread(fd, buf, sizeof buf - 1, 0);
    std::string holder(buf, got > 0 ? static_cast<std::size_t>(got) : 0);
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    why = "a running run holds this folder" + (holder.empty() ? std::string() : " (launcher pid " + holder + ")") +
          "; give another --out";
    close(fd);
    return -1;
  }
  const std::string me = std::to_string(getpid()) + "\n";
  if (ftruncate(fd, 0) != 0 || pwrite(fd, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
    // The lock holds without the PID in it; the PID only makes the refusal clearer.
  }
  return fd;
}

}  // namespace

bool file_system_full(const fs::path& dir) {
  struct statvfs st {};
  if (statvfs(dir.c_str(), &st) != 0) return false;
  const auto free_bytes = static_cast<unsigned long long>(st.f_bavail) * st.f_frsize;
  return free_bytes < 64 * 1024;  // not even a CSV row and a SQLite page more
}

double epoch_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string new_run_id() {
  std::random_device rd;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%08x%08x%08x%08x", rd(), rd(), rd(), rd());
  return buf;
}

void write_run_key(const fs::path& p, const std::string& run_id, const std::string& secret) {
  std::error_code ec;
  fs::remove(p, ec);
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error("cannot write " + p.string());
  const std::string text = run_id + "\n" + secret + "\n";
  const bool ok = ::fchmod(fd, 0600) == 0 && ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ::close(fd);
  if (!ok) throw std::runtime_error("cannot write " + p.string());
}

std::vector<int> local_ids_of(const RunOptions& opt, int robots) {
  std::vector<int> ids;
  if (!opt.distributed) {
    if (!opt.host.empty() || !opt.local_ids.empty()) {
      throw InputError(opt.host.empty() ? "--local-ids: value '" + opt.local_ids + "': only with --distributed"
                                        : "--host: value '" + opt.host + "': only with --distributed");
    }
    for (int i = 0; i < robots; ++i) ids.push_back(i);
    return ids;
  }
  if (opt.host.empty()) {
    throw InputError("--host: missing: --distributed needs this host's address (the one other hosts reach)");
  }
  if (!is_ipv4(opt.host)) throw InputError("--host: value '" + opt.host + "': not an IPv4 address");
  try {
    return parse_id_spec(opt.local_ids, robots);
  } catch (const IdSpecError& e) {
    throw InputError("--local-ids: value '" + opt.local_ids + "': " + e.what());
  }
}

std::string run_folder_state(const fs::path& dir) {
  using run_folder::File;
  std::error_code ec;
  if (fs::exists(run_folder::path(dir, File::kSummary), ec)) {
    // Finished only when the launcher's summary is whole: it names the run's status.
    const auto j = run_folder::read_summary(dir);
    if (j && run_folder::finished(*j)) return "a finished run (summary.json)";
    return "an incomplete run (summary.json is not a finished summary)";
  }
  if (fs::exists(run_folder::path(dir, File::kMetrics), ec) || fs::exists(run_folder::path(dir, File::kEvents), ec)) {
    return "an incomplete run (records without a summary.json: its launcher was killed or did not finish)";
  }
  return std::string();
}

RunDir::RunDir(const RunOptions& opt, const scenario::Scenario& s)
    : dir_(opt.out ? fs::path(*opt.out) : fs::path(default_run_dir())) {
  if (opt.out && opt.out->empty()) {
    throw InputError("--out: value '': an empty folder name (leave --out out for the default folder)");
  }
  const std::string bad = "--out: value '" + dir_.string() + "': ";
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw InputError(bad + "cannot create the folder");
  // One launcher per run folder: a second one into a running run's folder is
  // refused, and a finished run is overwritten only on request.
  std::string why;
  fd_ = hold_run_dir(dir_, why);
  if (fd_ < 0) throw InputError(bad + why);
  if (!opt.force) {
    if (const std::string state = run_folder_state(dir_); !state.empty()) {
      throw InputError(bad + "holds " + state + "; give --force to overwrite it");
    }
  }
  using run_folder::File;
  fs::create_directories(run_folder::path(dir_, File::kLogs), ec);
  fs::create_directories(run_folder::path(dir_, File::kDds), ec);
  if (ec) throw InputError(bad + "cannot create the folder");
  write_atomic(run_folder::path(dir_, File::kScenario), scenario::to_yaml(s));
  // monitor.state too: a monitor that never starts must not leave monitor
  // --add-event a previous run's record to carry on.
  for (const File stale : {File::kSummary, File::kProgress, File::kWorldStats, File::kAgentExits, File::kDistributed,
                           File::kMonitorState}) {
    fs::remove(run_folder::path(dir_, stale), ec);
  }
}

RunDir::~RunDir() {
  if (fd_ >= 0) close(fd_);
}

RunDds::RunDds(const RunOptions& opt, const scenario::Scenario& s, const fs::path& dir) {
  shard_size_ = opt.shard_size > 0 ? opt.shard_size : default_shard_size(s.robots);
  layout_.shards = (s.robots + shard_size_ - 1) / shard_size_;
  layout_.domain = pick_free_domain(static_cast<int>(getpid() % 200), layout_.shards, domain_locks_);
  if (opt.distributed) layout_.host = layout_.world_host = layout_.monitor_host = opt.host;
  // DDS Security: the run's own CA and one identity per role (launcher/security.hpp).
  const std::string pki = fs::absolute(security::pki_dir(dir.string())).string();
  std::error_code ec;
  fs::remove_all(pki, ec);
  secure_ = opt.security.value_or(opt.distributed);
  if (secure_) security::make_run_pki(pki, {layout_.domain, layout_.domain + layout_.shards - 1, s.robots, shard_size_});
  auto secured = [&](const std::string& xml, const std::string& identity) {
    return secure_ ? security::with_security(xml, security::security_section(pki, identity)) : xml;
  };
  using run_folder::File;
  write_atomic(run_folder::path(dir, File::kWorldXml), secured(cyclone_xml(layout_, Role::kWorld), security::kWorld));
  write_atomic(run_folder::path(dir, File::kMonitorXml), secured(cyclone_xml(layout_, Role::kMonitor), security::kMonitor));
  write_atomic(run_folder::path(dir, File::kWatchXml), secured(cyclone_xml(layout_, Role::kWatcher), security::kWatcher));  // swarm watch, swarm fault
  launcher_xml_ = secured(cyclone_xml(layout_, Role::kWatcher), security::kLauncher);  // process orders
  // One file per shard for all its agents: each agent's identity is robot-<id>, from its environment.
  for (int k = 0; k < layout_.shards; ++k) {
    write_atomic(run_folder::agent_xml(dir, k), secured(cyclone_xml(layout_, Role::kAgent, k), "${SWARM_IDENTITY}"));
  }
  write_atomic(run_folder::path(dir, File::kDomain), std::to_string(layout_.domain) + "\n");
}

RunDds::~RunDds() {
  for (int fd : domain_locks_) close(fd);
}

void announce_distributed(const RunOptions& opt, const scenario::Scenario& s, const fs::path& dir, const RunDds& dds,
                          const std::vector<int>& local_ids, double lease_s, const std::string& run_id) {
  const DdsLayout& l = dds.layout();
  DistributedInfo info;
  info.run_id = run_id;
  info.world = opt.host;
  info.domain = l.domain;
  info.shards = l.shards;
  info.shard_size = dds.shard_size();
  info.lease_s = lease_s;
  info.robots = s.robots;
  info.local_ids = local_ids;
  write_atomic(run_folder::path(dir, run_folder::File::kDistributed), to_json_text(info));
  std::vector<int> remote;
  for (int i = 0, j = 0; i < s.robots; ++i) {
    if (j < static_cast<int>(local_ids.size()) && local_ids[static_cast<std::size_t>(j)] == i) ++j;
    else remote.push_back(i);
  }
  // Under `swarm run --hosts` or `--slurm` (deploy/placement/remote.cpp) the launcher starts the other hosts' agents itself.
  if (std::getenv("SWARM_HOSTS_FILE") != nullptr) return;
  std::cerr << "swarm: distributed run " << dir.string() << ": world at " << opt.host << ", domain " << l.domain
            << " (UDP ports " << discovery_port(l.domain, 0) - 10 << "-" << discovery_port(l.domain + l.shards - 1, 0) + 1
            << "); on each other host: swarm agents " << dir.string() << " --ids "
            << (remote.empty() ? std::string("(none left)") : format_id_spec(remote)) << " --host THAT_HOST_ADDR"
            << " (copy the run folder there first)\n";
}

CpuLatencyHold::CpuLatencyHold(bool want) {
  if (!want) return;
  fd_ = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  const std::int32_t zero = 0;
  if (fd_ >= 0 && write(fd_, &zero, sizeof zero) != static_cast<ssize_t>(sizeof zero)) {
    close(fd_);
    fd_ = -1;
  }
}

CpuLatencyHold::~CpuLatencyHold() {
  if (fd_ >= 0) close(fd_);  // the kernel drops the request with the descriptor
}

namespace {

/// True while process `pid` runs (not ended, not a zombie).
bool process_running(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  if (!std::getline(in, stat)) return false;
  const auto close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] != 'Z';
}

}  // namespace

void wait_for_world_ready(const fs::path& run_dir, pid_t world, double timeout_s) {
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  std::error_code ec;
  while (Clock::now() < until && !fs::exists(run_folder::path(run_dir, run_folder::File::kWorldReady), ec) && process_running(world)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace swarm::launcher
