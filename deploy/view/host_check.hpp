// swarm view's answer to DNS rebinding: a page of another site whose name the
// attacker points at 127.0.0.1 reaches the view's port, but its requests carry
// that site's name in Host. The view answers only requests whose Host names an
// address (an IPv4 literal, a bracketed IPv6 literal, or localhost) and the
// view's own port; no name the attacker controls.
#pragma once

#include <algorithm>
#include <cctype>
#include <string>

namespace swarm::view {

/// True when a request with this Host header may be answered by a view bound to `port`.
inline bool host_allowed(const std::string& host_header, int port) {
  std::string name = host_header, port_text = "80";
  if (!name.empty() && name.front() == '[') {
    const auto close = name.find(']');
    if (close == std::string::npos) return false;
    const std::string rest = name.substr(close + 1);
    if (!rest.empty()) {
      if (rest[0] != ':') return false;
      port_text = rest.substr(1);
    }
    name = name.substr(1, close - 1);
    if (name.empty() || name.find_first_not_of("0123456789abcdefABCDEF:.") != std::string::npos) return false;
  } else {
    if (const auto colon = name.rfind(':'); colon != std::string::npos) {
      port_text = name.substr(colon + 1);
      name = name.substr(0, colon);
    }
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
    const bool ipv4 = !name.empty() && name.find_first_not_of("0123456789.") == std::string::npos &&
                      std::count(name.begin(), name.end(), '.') == 3;
    if (!ipv4 && name != "localhost") return false;
  }
  if (port_text.empty() || port_text.size() > 5 || port_text.find_first_not_of("0123456789") != std::string::npos) return false;
  return std::stoi(port_text) == port;
}

}  // namespace swarm::view
