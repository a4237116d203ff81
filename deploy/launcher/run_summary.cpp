#include "launcher/run_summary.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

namespace swarm::launcher {
namespace {

/// Reads the world's progress file: step, steps, alive.
bool read_progress(const fs::path& p, long long& step, long long& steps, int& alive) {
  std::ifstream in(p);
  return static_cast<bool>(in >> step >> steps >> alive);
}

/// The last row of metrics.csv, by column name (empty without rows).
std::map<std::string, double> read_last_metrics(const fs::path& p) {
  std::ifstream in(p);
  std::string header, line, last;
  std::map<std::string, double> out;
  if (!std::getline(in, header)) return out;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  std::stringstream hs(header), ls(last);
  std::string name, value;
  while (std::getline(hs, name, ',') && std::getline(ls, value, ',')) {
    try {
      out[name] = std::stod(value);
    } catch (const std::exception&) {
    }
  }
  return out;
}

/// Frames the agents refused (each agent prints its count in agents.log at exit).
std::uint64_t agents_rejected_frames(const fs::path& log) {
  std::ifstream in(log);
  std::uint64_t total = 0;
  const std::string tag = "rejected_messages swarm_frame ";
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find(tag);
    if (at != std::string::npos) total += std::strtoull(line.c_str() + at + tag.size(), nullptr, 10);
  }
  return total;
}

/// world_stats.json (nullopt when there is none or it is unreadable).
std::optional<nlohmann::json> read_world_stats(const fs::path& dir) {
  std::ifstream in(dir / "world_stats.json");
  nlohmann::json w;
  try {
    if (in >> w && w.is_object()) return w;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

}  // namespace

void print_progress(const fs::path& dir, const scenario::Scenario& s, double elapsed_s) {
  long long step = 0, steps = s.steps;
  int alive = s.robots;
  if (read_progress(dir / "progress", step, steps, alive)) {
    std::fprintf(stderr, "\r[swarm] step %lld/%lld (%.0f%%)  alive %d/%d  %.1f s   ", step, steps,
                 100.0 * static_cast<double>(step) / static_cast<double>(steps), alive, s.robots, elapsed_s);
  } else {
    std::fprintf(stderr, "\r[swarm] starting %d agents...  %.1f s   ", s.robots, elapsed_s);
  }
  std::fflush(stderr);
}

nlohmann::json read_monitor_summary(const fs::path& dir, const scenario::Scenario& s) {
  nlohmann::json j;
  {
    std::ifstream in(dir / "summary.json");
    if (in) {
      try {
        in >> j;
      } catch (const std::exception&) {
        j = nlohmann::json::object();
      }
    }
  }
  if (j.is_null() || !j.is_object()) {
    j = nlohmann::json::object();
    j["robots"] = s.robots;
    j["steps"] = s.steps;
    j["seed"] = s.seed;
    j["mode"] = scenario::to_string(s.mode);
    j["algorithm"] = scenario::to_string(s.algorithm);
    j["successful"] = false;
  }
  return j;
}

void merge_summary(nlohmann::json& j, const fs::path& dir, const LauncherFacts& f) {
  j["status"] = f.outcome.status;
  j["wall_s"] = f.wall_s;
  j["run_dir"] = dir.string();
  j["domain"] = f.domain;
  j["agent_processes"] = f.agent_processes;
  j["distributed"] = f.distributed;
  j["security"] = f.secure ? "on" : "off";
  if (f.distributed) {
    j["local_ids"] = f.local_ids;
    j["host"] = f.host;
  }
  // The robots still alive at the last recorded sample.
  const auto metrics = read_last_metrics(dir / "metrics.csv");
  if (metrics.count("alive")) j["alive"] = static_cast<int>(metrics.at("alive"));
  j["agents_exited_early"] = f.agents_exited_early;
  j["cpu_latency_held"] = f.cpu_latency_held;
  j["monitor_restarts_by_launcher"] = f.monitor_restarts;
  j["process_orders_carried_out"] = f.process_orders;
  // Messages refused because they claimed what is not theirs, by topic: the
  // world's (commands, hellos), the monitor's (snapshots), this launcher's
  // (process orders) and the agents' (frames).
  const auto w = read_world_stats(dir);
  nlohmann::json r = j.value("rejected_messages", nlohmann::json::object());
  if (w) r.update(w->value("rejected_messages", nlohmann::json::object()));
  r["swarm_process"] = f.rejected_process_orders;
  r["swarm_frame"] = agents_rejected_frames(dir / "logs" / "agents.log");
  j["rejected_messages"] = r;
  // CPU seconds each part used over the whole run (start-up and shut-down included).
  j["cpu_s"] = {{"world", f.world_cpu_s}, {"monitor", f.monitor_cpu_s}, {"agents", f.agents_cpu_s}};
  // Per agent process of this host: CPU from launch to the world's first step, and CPU per
  // wall second of stepping (the launcher's /proc readings at the first and last step).
  if (f.agent_processes > 0 && f.agents_at_first_step) {
    const double n = f.agent_processes;
    nlohmann::json a = {{"processes", f.agent_processes}, {"startup_s_per_agent", f.agents_at_first_step->cpu_s / n}};
    if (f.agents_at_last_step && f.agents_at_last_step->at_s > f.agents_at_first_step->at_s) {
      a["stepping_s_per_agent_per_s"] = (f.agents_at_last_step->cpu_s - f.agents_at_first_step->cpu_s) / n /
                                        (f.agents_at_last_step->at_s - f.agents_at_first_step->at_s);
    }
    j["agent_cpu"] = a;
  }
  // True when the record is a function of the seed alone: a lockstep run in which
  // the world decided nothing on the wall clock (no robot lost, hung or given up).
  j["seed_determined"] = false;
  if (w) {
    j["world_cpu_share"] = w->value("cpu_share", 0.0);
    // Lockstep: the world's CPU per agent it woke (a frame out, an answer in).
    const auto wakes = w->value("agent_wakes", 0.0);
    j["agent_wakes"] = wakes;
    if (wakes > 0 && j.value("mode", "") == "lockstep") {
      j["world_cpu_per_wake_us"] = w->value("stepping_cpu_s", 0.0) / wakes * 1e6;
    }
    j["seed_determined"] = w->value("seed_determined", false);
  }
  if (!f.outcome.message.empty()) j["message"] = f.outcome.message;
}

void print_summary(const fs::path& dir, const nlohmann::json& j) {
  auto num = [&](const char* k) { return j.contains(k) ? j[k].dump() : std::string("?"); };
  std::cout << "run " << dir.string() << ": " << j.value("status", "?") << ", " << num("steps_done") << " of "
            << num("steps") << " steps, " << num("robots") << " robots, " << j.value("algorithm", "?") << ", "
            << j.value("mode", "?") << ", seed " << num("seed") << "\n";
  if (j.contains("coherent")) {
    std::cout << "  coherent: " << (j.value("coherent", false) ? "yes" : "no")
              << "   successful: " << (j.value("successful", false) ? "yes" : "no");
    if (!j["disconnected_at"].is_null()) std::cout << " (disconnected at step " << j["disconnected_at"] << ")";
    std::cout << "\n";
  }
  if (j.contains("means")) {
    const auto& m = j["means"];
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "  means over %d samples: edge connectivity %.2f, vertex connectivity %.2f, area %.0f, "
                  "area per robot %.0f, largest component %.1f\n"
                  "  odometry shares: forward %.3f, turn %.3f, reverse %.3f, stop %.3f\n",
                  m.value("rows", 0), m.value("edge_connectivity", 0.0), m.value("vertex_connectivity", 0.0),
                  m.value("area", 0.0), m.value("area_per_robot", 0.0), m.value("largest", 0.0),
                  m.value("forward", 0.0), m.value("turn", 0.0), m.value("reverse", 0.0), m.value("stop", 0.0));
    std::cout << buf;
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "  wall %.2f s (start-up %.2f s), dropped messages %s\n", j.value("wall_s", 0.0),
                j.value("startup_s", 0.0), num("dropped_messages").c_str());
  std::cout << buf;
  if (j.contains("message")) std::cout << "  " << j["message"].get<std::string>() << "\n";
}

}  // namespace swarm::launcher
