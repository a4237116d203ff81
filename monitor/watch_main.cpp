// swarm_watch RUN_DIR: joins a running run's DDS domain and shows its latest
// measures on one refreshing terminal line, until the run ends.
#include <sys/ioctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <common/cli.hpp>

#include <atomic>
#include <cstdio>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "common/run_folder.hpp"
#include "dds/ports.hpp"
#include "monitor/dds/watch_node.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::size_t terminal_width() {
  winsize w{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 0) return w.ws_col;
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  CLI::App app{"swarm_watch: the live measures of a run"};
  swarm::monitor::WatchOptions opt;
  std::string config;
  app.add_option("run_dir", opt.run_dir, "the run folder (swarm run --out DIR)")->required();
  app.add_option("--timeout", opt.timeout_s, "seconds to wait for the run's monitor")->check(swarm::cli::in_range(0, 86400));
  app.add_option("--dds-config", config, "Cyclone DDS configuration (default: RUN_DIR/dds/watch.xml, else agent.xml)");
  swarm::cli::add_version(app, "swarm_watch");
  if (const auto rc = swarm::cli::parse(app, argc, argv, "swarm_watch")) return *rc;  // bad arguments: one line, 2

  // The launcher writes the domain before it starts anything: a watcher started
  // together with its run waits for it.
  const std::string domain_path = opt.run_dir + "/dds/domain";
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(opt.timeout_s);
  while (!fs::exists(domain_path) && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::ifstream domain_file(domain_path);
  if (!(domain_file >> opt.domain)) {
    std::cerr << "swarm_watch: " << opt.run_dir << "/dds/domain: cannot read the run's DDS domain (is '" << opt.run_dir
              << "' a run folder?)\n";
    return swarm::exit_code::kBadInput;
  }
  if (config.empty()) {
    // The watcher's own configuration peers with both the world and the monitor;
    // an older run folder only has the agents' one.
    for (const auto f : {swarm::run_folder::File::kWatchXml, swarm::run_folder::File::kAgentXml}) {
      const fs::path p = swarm::run_folder::path(opt.run_dir, f);
      if (fs::exists(p)) {
        config = fs::absolute(p).string();
        break;
      }
    }
  }
  if (config.empty() || !fs::exists(config)) {
    std::cerr << "swarm_watch: no Cyclone DDS configuration in " << opt.run_dir << "/dds\n";
    return swarm::exit_code::kBadInput;
  }
  // A participant made before the run's world and monitor listen is heard only
  // when it resends its discovery message, after most of its lease (4 s): a
  // lockstep run of a few seconds was over by then and the watcher saw none of
  // it. As the launcher does, wait until both hold their discovery ports on
  // this host (a world or monitor on another host: the wait ends at its bound).
  const auto ports_until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  auto waiting = [&] {
    const auto now = std::chrono::steady_clock::now();
    return now < ports_until && now < give_up && !fs::exists(swarm::run_folder::path(opt.run_dir, swarm::run_folder::File::kSummary)) &&
           !(swarm::wire::udp_port_bound(swarm::wire::discovery_port(opt.domain, 0)) &&
             swarm::wire::udp_port_bound(swarm::wire::discovery_port(opt.domain, 1)));
  };
  while (waiting()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  setenv("CYCLONEDDS_URI", ("file://" + fs::absolute(config).string()).c_str(), 1);
  opt.refresh = isatty(STDOUT_FILENO) != 0;
  opt.width = opt.refresh ? terminal_width() : 0;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    return swarm::monitor::run_watch(opt, g_stop);
  } catch (const std::exception& e) {
    std::cerr << "swarm_watch: " << e.what() << "\n";
    return swarm::exit_code::kFailed;
  } catch (...) {
    std::fputs("swarm watch: an unexpected error\n", stderr);
    return swarm::exit_code::kFailed;
  }
}
