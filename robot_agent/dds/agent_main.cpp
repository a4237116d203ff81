#include "robot_agent/dds/agent_main.hpp"

#include <CLI/CLI.hpp>
#include <common/cli.hpp>
#include <common/exit_codes.hpp>
#include <dds/ddsrt/random.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <signal.h>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <thread>

#include "common/vouch.hpp"
#include "process/fork_server.hpp"
#include "robot_agent/dds/security_warmup.hpp"
#include "scenario/yaml_input.hpp"

namespace swarm::agent {
namespace {

std::atomic<bool> g_stop{false};

/// The fork server's scenario, loaded once before its first fork (agent_fork_server).
struct Preloaded {
  std::string path, text;
  scenario::Scenario s;
};
const Preloaded* g_preloaded = nullptr;

/// The scenario at `path`: the fork server's copy when the file still holds the
/// text it was parsed from (the same text parses to the same Scenario), else loaded.
scenario::Scenario scenario_at(const std::string& path) {
  if (g_preloaded != nullptr && path == g_preloaded->path) {
    try {
      if (scenario::read_input_file(path, "scenario") == g_preloaded->text) return g_preloaded->s;
    } catch (const scenario::ScenarioError&) {
      // load() below says why, in its own words
    }
  }
  return scenario::load(path, {});
}
void on_signal(int) { g_stop = true; }

/// For tests only (tests/integration/isolation_test.cpp): with
/// SWARM_TEST_BEFORE_HELLO=ID:exit or ID:stop (optionally :FILE, then only while
/// FILE exists) in its environment, robot ID's agent exits with code 1, or stops
/// itself (SIGSTOP), before its hello: an agent that crashes or hangs at start-up
/// or right after a restart. ID may be *, every agent; with the action wait
/// (*:wait:FILE) it waits while FILE exists, at most 60 s (tests/integration/
/// security_test.cpp: a rogue's hellos come first). Returns true when it is to exit.
bool test_fault_before_hello(const std::string& name, int id) {
  const char* v = std::getenv("SWARM_TEST_BEFORE_HELLO");
  if (!v || !*v) return false;
  const std::string spec(v);
  const auto a = spec.find(':');
  if (a == std::string::npos || (spec.substr(0, a) != std::to_string(id) && spec.substr(0, a) != "*")) return false;
  const auto b = spec.find(':', a + 1);
  const std::string action = spec.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
  if (b != std::string::npos && !std::filesystem::exists(spec.substr(b + 1))) return false;
  spdlog::error("{} {}: SWARM_TEST_BEFORE_HELLO={}: {} before its hello", name, id, spec, action);
  if (action == "stop") std::raise(SIGSTOP);
  if (action == "wait" && b != std::string::npos) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::filesystem::exists(spec.substr(b + 1)) && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  return action == "exit";
}

}  // namespace

int agent_main(int argc, char** argv, const ProgramInfo& info, const BrainFactory& make) {
  CLI::App app{info.description.empty() ? info.name + ": one robot of a swarm run" : info.description};
  std::string scenario_path;
  AgentOptions opt;
  app.add_option("--scenario", scenario_path, "the run's resolved scenario file (RUN_DIR/scenario.yaml)")->required();
  app.add_option("--id", opt.id, "robot id, 0 .. robots - 1")->required();
  app.add_option("--domain", opt.domain, "DDS domain id of the robot's shard")->check(cli::in_range(0, 230));
  app.add_option("--lease", opt.lease_s, "participant lease, seconds")->check(cli::in_range(0.01, 600));
  if (info.own_arguments) {
    app.allow_extras();
    app.footer("Other arguments are the program's own (agent_command's after the program).");
  }
  cli::add_version(app, info.name);
  if (const auto rc = cli::parse(app, argc, argv, info.name)) return *rc;  // bad arguments: one line, 2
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
    const scenario::Scenario s = scenario_at(scenario_path);
    if (opt.id < 0 || opt.id >= s.robots) {
      std::fprintf(stderr, "%s: --id %d is outside the run's robots 0..%d\n", info.name.c_str(), opt.id, s.robots - 1);
      return exit_code::kBadInput;
    }
    AgentSetup setup;
    setup.id = opt.id;
    setup.scenario = &s;
    setup.seed = scenario::derive_seed(s.seed, scenario::kController, static_cast<std::uint64_t>(opt.id));
    if (info.own_arguments) setup.args = app.remaining();
    std::unique_ptr<Brain> brain;
    try {
      brain = make(setup);
    } catch (const BadArgument& e) {
      std::fprintf(stderr, "%s: %s\n", info.name.c_str(), e.what());
      return exit_code::kBadInput;
    }
    if (test_fault_before_hello(info.name, opt.id)) return exit_code::kFailed;
    return run_agent(s, opt, *brain, g_stop);
  } catch (const scenario::ScenarioError& e) {
    std::fprintf(stderr, "%s: %s\n", info.name.c_str(), e.what());
    return exit_code::kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s %d: %s\n", info.name.c_str(), opt.id, e.what());
    return exit_code::kFailed;
  } catch (...) {
    std::fprintf(stderr, "%s: an unexpected error\n", info.name.c_str());
    return exit_code::kFailed;
  }
}

bool is_fork_server(int argc, char** argv) { return argc >= 3 && std::string_view(argv[1]) == "--fork-server"; }

int agent_fork_server(int argc, char** argv, const ProgramInfo& info, const BrainFactory& make) {
  int fd = -1;
  try {
    fd = std::stoi(argv[2]);
  } catch (const std::exception&) {
  }
  if (fd < 3) {
    std::fprintf(stderr, "%s: --fork-server: value '%s': not a file descriptor the launcher passed (3 or more)\n",
                 info.name.c_str(), argv[2]);
    return exit_code::kBadInput;
  }
  // The run's scenario, parsed once here (each robot checks the file still holds it).
  // (Named in the server's environment, not its command line, which names no run:
  // counting a run's processes by its scenario's path counts robots only.)
  static Preloaded pre;
  if (const char* path = std::getenv("SWARM_FORK_SERVER_SCENARIO"); path != nullptr && *path != '\0') {
    try {
      pre.path = path;
      pre.text = scenario::read_input_file(pre.path, "scenario");
      pre.s = scenario::load_text(pre.text, pre.path, {});
      g_preloaded = &pre;
    } catch (const scenario::ScenarioError&) {
      // each robot loads it and says what is wrong, as an exec'd one would
    }
  }
  // OpenSSL's first use (its configuration, providers, the HMAC that marks every
  // message: common/vouch.hpp) made once, here, rather than in every robot.
  (void)vouch::tag("fork server", {"warm-up"});
  // A secured run's plugins and OpenSSL's first use of their algorithms, once here too.
  if (const char* pki = std::getenv("SWARM_FORK_SERVER_PKI"); pki != nullptr && *pki != '\0') warm_up_security(pki);
  // The argv area, where each robot writes its own command line (/proc/PID/cmdline).
  char* title = argv[0];
  const std::size_t title_size = static_cast<std::size_t>(argv[argc - 1] + std::strlen(argv[argc - 1]) + 1 - argv[0]);
  return process::serve_forks(fd, title, title_size, [&](std::vector<std::string>& args) {
    // Cyclone seeds its process-wide random generator once, when the library is
    // loaded (ddsrt's constructor): here, in the server. Its participant GUIDs
    // come from a seed of their own (0.10's ddsi_iid_init reads /dev/urandom, for
    // forks), but its other draws (entity handles, names, timed-event jitter)
    // would repeat the same sequence in every robot: reseeded per robot.
    ddsrt_random_init();
    std::vector<char*> ptrs;
    for (auto& a : args) ptrs.push_back(a.data());
    ptrs.push_back(nullptr);
    return agent_main(static_cast<int>(args.size()), ptrs.data(), info, make);
  });
}

}  // namespace swarm::agent
