#include "launcher/launch.hpp"
#include "common/run_folder.hpp"

#include <filesystem>

#include "launcher/security.hpp"

namespace swarm::launcher {

namespace fs = std::filesystem;

std::string RunPlan::scenario() const { return file(run_folder::File::kScenario); }
std::string RunPlan::file(run_folder::File f) const { return run_folder::path(dir, f).string(); }

std::string RunPlan::uri(run_folder::File f) const {
  return "CYCLONEDDS_URI=file://" + fs::absolute(run_folder::path(dir, f)).string();
}

Command world_command(const RunPlan& p) {
  // The world's and the monitor's own leases stay at their longer defaults: only
  // the agents' lease decides how soon a dead robot is noticed.
  return {{p.bin + "/world_server", "--scenario", p.scenario(), "--run-dir", p.dir, "--domain", std::to_string(p.domain),
           "--shard-size", std::to_string(p.shard_size), "--realtime-delivery", p.realtime_delivery, "--launch-epoch",
           std::to_string(p.launch_epoch), "--startup-timeout", std::to_string(p.startup_timeout_s)},
          {p.uri(run_folder::File::kWorldXml)},
          p.file(run_folder::File::kWorldLog),
          0};
}

Command monitor_command(const RunPlan& p, bool resume) {
  Command c{{p.bin + "/monitor", "--scenario", p.scenario(), "--run-dir", p.dir, "--domain", std::to_string(p.domain)},
            {p.uri(run_folder::File::kMonitorXml)},
            p.file(run_folder::File::kMonitorLog),
            p.monitor_nice};
  if (resume) {
    c.argv.push_back("--resume");
  } else {
    // Its participant only once the world listens (run.cpp's start_run).
    c.argv.insert(c.argv.end(), {"--after", p.file(run_folder::File::kWorldReady)});
  }
  return c;
}

Command add_event_command(const RunPlan& p, long long step, const std::string& kind, const std::string& detail) {
  return {{p.bin + "/monitor", "--scenario", p.scenario(), "--run-dir", p.dir, "--add-event", kind, "--step",
           std::to_string(step), "--detail", detail},
          {},
          p.file(run_folder::File::kMonitorLog),
          0};
}

FleetConfig fleet_config(const RunPlan& p) {
  FleetConfig c;
  c.bin_dir = p.bin;
  c.agent_command = p.agent_command;
  c.scenario = p.scenario();
  c.domain = p.domain;
  c.shard_size = p.shard_size;
  c.lease_s = p.lease_s;
  for (int k = 0; k < p.shards; ++k) {
    c.shard_configs.push_back(
        fs::absolute(run_folder::agent_xml(p.dir, k)).string());
  }
  c.log = p.file(run_folder::File::kAgentsLog);
  c.nice = p.agent_nice;
  c.spawn = p.agent_spawn;
  if (security::run_secured(p.dir)) c.pki_dir = fs::absolute(fs::path(security::pki_dir(p.dir))).string();
  return c;
}

pid_t start(process::Children& kids, const Command& c) { return kids.spawn(c.argv, c.env, c.log, c.nice); }

}  // namespace swarm::launcher
