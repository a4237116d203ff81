// robot_agent: one robot. Sees only its own sensors and the radio, over DDS.
#include <signal.h>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdio>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "robot_agent/dds/agent_node.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

/// For tests only (tests/integration/isolation_test.cpp): with
/// SWARM_TEST_BEFORE_HELLO=ID:exit or ID:stop (optionally :FILE, then only while
/// FILE exists) in its environment, robot ID's agent exits with code 1, or stops
/// itself (SIGSTOP), before its hello: an agent that crashes or hangs at start-up
/// or right after a restart. Returns true when it is to exit.
bool test_fault_before_hello(int id) {
  const char* v = std::getenv("SWARM_TEST_BEFORE_HELLO");
  if (!v || !*v) return false;
  const std::string spec(v);
  const auto a = spec.find(':');
  if (a == std::string::npos || spec.substr(0, a) != std::to_string(id)) return false;
  const auto b = spec.find(':', a + 1);
  const std::string action = spec.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
  if (b != std::string::npos && !std::filesystem::exists(spec.substr(b + 1))) return false;
  spdlog::error("robot_agent {}: SWARM_TEST_BEFORE_HELLO={}: {} before its hello", id, spec, action);
  if (action == "stop") std::raise(SIGSTOP);
  return action == "exit";
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm robot agent"};
  std::string scenario_path;
  swarm::agent::AgentOptions opt;
  app.add_option("--scenario", scenario_path, "resolved scenario file")->required();
  app.add_option("--id", opt.id, "robot id")->required();
  app.add_option("--domain", opt.domain, "DDS domain id");
  app.add_option("--lease", opt.lease_s, "participant lease, seconds");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // bad arguments: 2, as everywhere in swarm
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // The launcher starts agents with SIGTERM blocked (deploy/launcher/fleet.cpp),
  // so that one sent during start-up is not the default action's death (exit
  // 143, counted as an early exit): it is delivered here, to the handler.
  sigset_t term;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  sigprocmask(SIG_UNBLOCK, &term, nullptr);
  try {
    const auto s = swarm::scenario::load(scenario_path, {});
    if (opt.id < 0 || opt.id >= s.robots) {
      spdlog::error("robot_agent: --id {} is outside the run's robots 0..{}", opt.id, s.robots - 1);
      return 2;
    }
    if (test_fault_before_hello(opt.id)) return 1;
    return swarm::agent::run_agent(s, opt, g_stop);
  } catch (const swarm::scenario::ScenarioError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("robot_agent {}: {}", opt.id, e.what());
    return 1;
  } catch (...) {
    std::fputs("robot_agent: an unexpected error\n", stderr);
    return 1;
  }
}
