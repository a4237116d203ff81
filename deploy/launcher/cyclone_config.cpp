#include "launcher/cyclone_config.hpp"

#include <fcntl.h>
#include <netinet/in.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace swarm::launcher {
namespace {

constexpr int kWorldIndex = 0;
constexpr int kMonitorIndex = 1;
constexpr int kHighestDomain = 230;  // 7400 + 250 x 230 + 14 stays below 65536

bool udp_port_free(int port) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  a.sin_port = htons(static_cast<uint16_t>(port));
  const bool ok = bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  close(fd);
  return ok;
}

}  // namespace

int default_shard_size(int robots) {
  constexpr int kSmallest = 32, kMostDomains = 32;
  return std::max(kSmallest, (robots + kMostDomains - 1) / kMostDomains);
}

int first_ephemeral_port() {
  std::ifstream in("/proc/sys/net/ipv4/ip_local_port_range");
  int low = 0, high = 0;
  if (in >> low >> high && low > 0) return low;
  return 32768;  // the kernel's default
}

int highest_safe_domain(int ephemeral_low) {
  // The highest fixed port of domain d is the monitor's data port, discovery_port(d, 1) + 1.
  int d = 0;
  while (d + 1 <= kHighestDomain && discovery_port(d + 1, 1) + 1 < ephemeral_low) ++d;
  return d;
}

namespace {

std::string peer(const std::string& host, int port) {
  return "        <Peer address=\"" + host + ":" + std::to_string(port) + "\"/>\n";
}

std::string domain_xml(const DdsLayout& l, const std::string& id, const std::string& index,
                       const std::string& peers, bool small) {
  std::string xml =
      "  <Domain id=\"" + id + "\">\n"
      "    <General>\n"
      "      <Interfaces><NetworkInterface address=\"" + l.host + "\"/></Interfaces>\n"
      "      <AllowMulticast>false</AllowMulticast>\n"
      "    </General>\n"
      "    <Discovery>\n"
      "      <ParticipantIndex>" + index + "</ParticipantIndex>\n"
      "      <Peers>\n" + peers +
      "      </Peers>\n"
      "    </Discovery>\n";
  if (small) {
    // Agents are many: few threads, small stacks.
    xml +=
        "    <Internal>\n"
        "      <MultipleReceiveThreads>false</MultipleReceiveThreads>\n"
        "    </Internal>\n"
        "    <Threads>\n"
        "      <Thread name=\"recv\"><StackSize>256 KiB</StackSize></Thread>\n"
        "      <Thread name=\"tev\"><StackSize>256 KiB</StackSize></Thread>\n"
        "      <Thread name=\"gc\"><StackSize>128 KiB</StackSize></Thread>\n"
        "      <Thread name=\"dq.builtins\"><StackSize>256 KiB</StackSize></Thread>\n"
        "      <Thread name=\"dq.user\"><StackSize>256 KiB</StackSize></Thread>\n"
        "    </Threads>\n";
  }
  // SWARM_DDS_TRACE=DIR (a diagnosis, README "DDS Security"): Cyclone's finest trace of every
  // participant in DIR/INDEX-IDENTITY-DOMAIN.log (the handshakes' states, with timestamps).
  const char* trace = std::getenv("SWARM_DDS_TRACE");
  const std::string out = trace && *trace ? std::string(trace) + "/" + index + "-${SWARM_IDENTITY:-x}-" + id + ".log"
                                          : std::string("stderr");
  xml += std::string("    <Tracing><Verbosity>") + (trace && *trace ? "finest" : "warning") + "</Verbosity><OutputFile>" +
         out + "</OutputFile></Tracing>\n  </Domain>\n";
  return xml;
}

}  // namespace

std::string cyclone_xml(const DdsLayout& l, Role role, int shard) {
  const int world_port = discovery_port(l.domain, kWorldIndex);
  const int monitor_port = discovery_port(l.domain, kMonitorIndex);
  std::string body;
  switch (role) {
    case Role::kWorld:
      // One domain per shard: the world is index 0 on each. It looks for no one: every
      // other participant (the monitor too) is made after the world listens, and finds
      // it (run.cpp's start_run); each then learns of the world last, from the world's
      // answer, and so sends the handshake request of a secured run (security.hpp).
      // At its end the world deletes its writers at once (WriterLingerDuration 0): the
      // final snapshot is waited for explicitly (world_node.cpp finish), and the agents
      // that read their stop frame exit without acknowledging it; lingering on those
      // frames kept the world 0.13-0.17 s after its last step (4 interleaved pairs, 20 x
      // 100,000). An agent whose stop frame was lost sees the world go, and the
      // launcher stops what still runs.
      for (int k = 0; k < l.shards; ++k) {
        std::string d = domain_xml(l, std::to_string(l.domain + k), std::to_string(kWorldIndex), std::string(), false);
        d.insert(d.rfind("    <Tracing>"), "    <Internal><WriterLingerDuration>0s</WriterLingerDuration></Internal>\n");
        body += d;
      }
      break;
    case Role::kMonitor:
      body = domain_xml(l, "any", std::to_string(kMonitorIndex), peer(l.world_host, world_port), false);
      break;
    case Role::kAgent:
      // An agent knows only the world: agents never discover each other, nor the monitor.
      body = domain_xml(l, "any", "none", peer(l.world_host, discovery_port(l.domain + shard, kWorldIndex)), true);
      break;
    case Role::kWatcher:
      body = domain_xml(l, "any", "none", peer(l.world_host, world_port) + peer(l.monitor_host, monitor_port), true);
      break;
  }
  return "<CycloneDDS xmlns=\"https://cdds.io/config\">\n" + body + "</CycloneDDS>\n";
}

namespace {

/// True when the folder open as `fd` is a directory of this user that no one else may write.
bool private_folder(int fd) {
  struct stat st{};
  return fstat(fd, &st) == 0 && S_ISDIR(st.st_mode) && st.st_uid == geteuid() && (st.st_mode & 022) == 0;
}

/// Opens (making it when missing, 0700) the folder of this user's domain locks; throws when
/// it is a symlink, another user's, or writable by others: the locks are then not ours to trust.
int open_lock_folder(const std::string& path) {
  if (mkdir(path.c_str(), 0700) != 0 && errno != EEXIST) {
    throw std::runtime_error("cannot make the DDS domain lock folder " + path + ": " + std::strerror(errno));
  }
  const int fd = open(path.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    throw std::runtime_error("the DDS domain lock folder " + path + " cannot be opened (" + std::strerror(errno) +
                             "; a symlink is refused): remove it, or set XDG_RUNTIME_DIR");
  }
  if (!private_folder(fd)) {
    close(fd);
    throw std::runtime_error("the DDS domain lock folder " + path + " is not this user's own (owner uid " +
                             std::to_string(geteuid()) + ", not writable by others): remove it, or set XDG_RUNTIME_DIR");
  }
  return fd;
}

/// Takes this user's lock of domain d (a file in the folder `dir_fd`) without
/// waiting; returns its fd, or -1 when another launcher of this user holds it.
/// The fd is close-on-exec: children do not hold it.
int lock_domain(int dir_fd, int d) {
  const std::string name = "domain-" + std::to_string(d) + ".lock";
  const int fd = openat(dir_fd, name.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd < 0) return -1;
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

}  // namespace

std::string domain_lock_folder() {
  // $XDG_RUNTIME_DIR (systemd's /run/user/UID) when it is this user's; else a folder of this uid under /tmp.
  if (const char* x = std::getenv("XDG_RUNTIME_DIR"); x && x[0] == '/') {
    const int fd = open(x, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    const bool ours = fd >= 0 && private_folder(fd);
    if (fd >= 0) close(fd);
    if (ours) return std::string(x) + "/swarm-locks";
  }
  return "/tmp/swarm-locks-" + std::to_string(geteuid());
}

int pick_free_domain(int hint, int count, std::vector<int>& lock_fds) {
  // Only domains whose fixed ports lie below the kernel's ephemeral range: there
  // no other process's port-0 socket (another run's agents, say) can take them.
  const int max_domain = highest_safe_domain(first_ephemeral_port());
  const int dir_fd = open_lock_folder(domain_lock_folder());
  struct CloseDir {
    int fd;
    ~CloseDir() { close(fd); }
  } close_dir{dir_fd};
  for (int k = 0; k < max_domain; ++k) {
    const int d = 1 + (hint + k) % max_domain;
    if (d + count - 1 > max_domain) continue;
    std::vector<int> fds;
    for (int j = 0; j < count; ++j) {
      const int fd = lock_domain(dir_fd, d + j);
      if (fd < 0) break;
      fds.push_back(fd);
    }
    auto release = [&] {
      for (int fd : fds) close(fd);
    };
    if (static_cast<int>(fds.size()) < count) {
      release();
      continue;
    }
    bool free = true;
    for (int idx : {kWorldIndex, kMonitorIndex}) {
      const int p = discovery_port(d, idx);
      free = free && udp_port_free(p) && udp_port_free(p + 1);
    }
    for (int j = 1; free && j < count; ++j) {
      const int p = discovery_port(d + j, kWorldIndex);
      free = udp_port_free(p) && udp_port_free(p + 1);
    }
    if (free) {
      lock_fds.insert(lock_fds.end(), fds.begin(), fds.end());
      return d;
    }
    release();
  }
  throw std::runtime_error("no free DDS domain on this host: domains 1-" + std::to_string(max_domain) +
                           " (fixed UDP ports below the ephemeral range from " + std::to_string(first_ephemeral_port()) +
                           ") are all held by this user's other runs or have their ports in use");
}

}  // namespace swarm::launcher
