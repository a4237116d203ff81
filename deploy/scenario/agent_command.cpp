#include "scenario/agent_command.hpp"

#include <filesystem>
#include <sstream>

namespace swarm::scenario {

std::vector<std::string> read_agent_command(const FieldReader& r, const YAML::Node& n) {
  constexpr const char* kKey = "agent_command";
  constexpr const char* kWhat = "expected a program and its arguments: a string or a list of strings";
  std::vector<std::string> out;
  if (n.IsScalar()) {
    std::istringstream words(n.Scalar());
    for (std::string w; words >> w;) out.push_back(w);
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      const auto key = std::string(kKey) + "[" + std::to_string(i) + "]";
      if (!n[i].IsScalar()) r.fail(key, n[i], "expected a string");
      out.push_back(n[i].Scalar());
      if (out.back().empty()) r.fail(key, n[i], "empty");
    }
  } else {
    r.fail(kKey, n, kWhat);
  }
  if (out.empty() || out.front().empty()) r.fail(kKey, n, kWhat);
  if (out.size() > 256) r.fail(kKey, n, "more than 256 words");
  std::string& program = out.front();
  if (program.find('/') != std::string::npos) {
    std::error_code ec;
    const auto abs = std::filesystem::absolute(program, ec);
    if (ec) r.fail(kKey, n, "cannot make the path absolute: " + ec.message());
    program = abs.lexically_normal().string();
  }
  return out;
}

}  // namespace swarm::scenario
