#include "robot_agent/sdk/swarm_sdk.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "robot_agent/dds/agent_main.hpp"

namespace swarm::sdk {

Context::Context(int id, const scenario::Scenario& s, std::uint64_t seed, const std::vector<std::string>& args)
    : id_(id), s_(&s), seed_(seed) {
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a.size() < 3 || a.compare(0, 2, "--") != 0) {
      throw BadArgument("argument '" + a + "': expected --name value, --name=value or --name");
    }
    std::string name = a.substr(2), value;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    } else if (k + 1 < args.size() && args[k + 1].compare(0, 2, "--") != 0) {
      value = args[++k];
    }
    if (name.empty()) throw BadArgument("argument '" + a + "': no name");
    for (const auto& [n, v] : args_) {
      if (n == name) throw BadArgument("--" + name + ": given twice");
    }
    args_.emplace_back(name, value);
  }
}

double Context::turn_rate() const { return s_->turn_rate_rad(); }

Wheels Context::forward(double factor) const {
  const double v = s_->speed * factor;
  return {v, v, MotionKind::kForward};
}

Wheels Context::turn(int direction) const {
  const double w = turn_rate() * wheelbase() / 2.0;  // wheel speed for the turn rate, as robot_agent/core
  const double d = direction >= 0 ? 1.0 : -1.0;
  return {-d * w, d * w, MotionKind::kTurn};
}

Wheels Context::reverse() const { return {-s_->speed, -s_->speed, MotionKind::kReverse}; }

Wheels Context::stop() const { return {0.0, 0.0, MotionKind::kStop}; }

std::int64_t Context::turn_steps(double angle_rad) const { return std::llround(std::abs(angle_rad) / turn_rate()); }

const std::string* Context::find(const std::string& name) const {
  asked_.insert(name);
  for (const auto& [n, v] : args_) {
    if (n == name) return &v;
  }
  return nullptr;
}

long long Context::integer(const std::string& name, long long fallback) const {
  const std::string* v = find(name);
  if (!v) return fallback;
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(v->c_str(), &end, 10);
  if (v->empty() || *end != '\0' || errno == ERANGE) throw BadArgument("--" + name + ": value '" + *v + "': expected an integer");
  return x;
}

double Context::number(const std::string& name, double fallback) const {
  const std::string* v = find(name);
  if (!v) return fallback;
  char* end = nullptr;
  const double x = std::strtod(v->c_str(), &end);
  if (v->empty() || *end != '\0' || !std::isfinite(x)) throw BadArgument("--" + name + ": value '" + *v + "': expected a number");
  return x;
}

std::string Context::text(const std::string& name, const std::string& fallback) const {
  const std::string* v = find(name);
  if (!v) return fallback;
  if (v->empty()) throw BadArgument("--" + name + ": no value");
  return *v;
}

bool Context::flag(const std::string& name) const {
  const std::string* v = find(name);
  if (!v) return false;
  if (v->empty() || *v == "true" || *v == "1") return true;
  if (*v == "false" || *v == "0") return false;
  throw BadArgument("--" + name + ": value '" + *v + "': expected true or false");
}

std::vector<std::string> Context::unused() const {
  std::vector<std::string> out;
  for (const auto& [n, v] : args_) {
    if (!asked_.count(n)) out.push_back("--" + n);
  }
  return out;
}

namespace detail {

int run_program(int argc, char** argv, const Factory& make) {
  agent::ProgramInfo info;
  info.name = argc > 0 && argv[0] ? std::filesystem::path(argv[0]).filename().string() : "robot program";
  info.description = info.name + ": a robot program written with the swarm SDK (robot_agent/sdk)";
  info.own_arguments = true;
  // The context outlives the controller, which may keep a reference to it.
  std::optional<Context> ctx;
  return agent::agent_main(argc, argv, info, [&](const agent::AgentSetup& a) {
    ctx.emplace(a.id, *a.scenario, a.seed, a.args);
    auto brain = make(*ctx);
    if (const auto unused = ctx->unused(); !unused.empty()) {
      throw BadArgument(unused.front() + ": unknown option (the controller does not ask for it)");
    }
    return brain;
  });
}

}  // namespace detail
}  // namespace swarm::sdk
