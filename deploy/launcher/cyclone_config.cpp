#include "launcher/cyclone_config.hpp"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <stdexcept>

namespace swarm::launcher {
namespace {

constexpr int kWorldIndex = 0;
constexpr int kMonitorIndex = 1;
constexpr int kMaxDomain = 230;  // 7400 + 250 x 230 + 14 stays below 65536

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

int discovery_port(int domain, int index) { return 7400 + 250 * domain + 10 + 2 * index; }

std::string cyclone_xml(const DdsLayout& l, Role role) {
  std::string index = "none";
  std::string peers;
  auto peer = [](const std::string& host, int port) {
    return "        <Peer address=\"" + host + ":" + std::to_string(port) + "\"/>\n";
  };
  switch (role) {
    case Role::kWorld:
      index = std::to_string(kWorldIndex);
      peers = peer(l.monitor_host, discovery_port(l.domain, kMonitorIndex));
      break;
    case Role::kMonitor:
      index = std::to_string(kMonitorIndex);
      peers = peer(l.world_host, discovery_port(l.domain, kWorldIndex));
      break;
    case Role::kAgent:
      peers = peer(l.world_host, discovery_port(l.domain, kWorldIndex)) +
              peer(l.monitor_host, discovery_port(l.domain, kMonitorIndex));
      break;
  }
  std::string xml =
      "<CycloneDDS xmlns=\"https://cdds.io/config\">\n"
      "  <Domain id=\"any\">\n"
      "    <General>\n"
      "      <Interfaces><NetworkInterface address=\"" + l.host + "\"/></Interfaces>\n"
      "      <AllowMulticast>false</AllowMulticast>\n"
      "    </General>\n"
      "    <Discovery>\n"
      "      <ParticipantIndex>" + index + "</ParticipantIndex>\n"
      "      <Peers>\n" + peers +
      "      </Peers>\n"
      "    </Discovery>\n";
  if (role == Role::kAgent) {
    // Agents are many: keep their threads few and their stacks small.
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
  xml +=
      "    <Tracing><Verbosity>warning</Verbosity><OutputFile>stderr</OutputFile></Tracing>\n"
      "  </Domain>\n"
      "</CycloneDDS>\n";
  return xml;
}

int pick_free_domain(int hint) {
  for (int k = 0; k < kMaxDomain; ++k) {
    const int d = 1 + (hint + k) % kMaxDomain;
    bool free = true;
    for (int idx : {kWorldIndex, kMonitorIndex}) {
      const int p = discovery_port(d, idx);
      free = free && udp_port_free(p) && udp_port_free(p + 1);
    }
    if (free) return d;
  }
  throw std::runtime_error("no free DDS domain on this host (ports 7650..65000 in use)");
}

}  // namespace swarm::launcher
