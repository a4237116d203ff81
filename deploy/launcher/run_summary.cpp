#include "launcher/run_summary.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

namespace swarm::launcher {
namespace {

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

}  // namespace

std::string robot_program_name(const scenario::Scenario& s) {
  return s.agent_command.empty() ? std::string("robot_agent") : fs::path(s.agent_command.front()).filename().string();
}

std::string first_error_line(const fs::path& agents_log, const std::string& program) {
  std::ifstream in(agents_log);
  std::string fallback;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(program + ": ", 0) == 0 || line.find("[error]") != std::string::npos ||
        line.find("[critical]") != std::string::npos) {
      return line;
    }
    if (fallback.empty()) {
      std::string lower = line;
      for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (lower.find("error") != std::string::npos) fallback = line;
    }
  }
  return fallback;
}

std::optional<std::string> world_startup_failure(const fs::path& dir) {
  const auto w = run_folder::read_world_stats(dir);
  if (!w || w->startup_failure.empty()) return std::nullopt;
  return w->startup_failure;
}

std::string RunProgress::line(double elapsed_s, bool last) {
  char buf[256];
  if (!read_) {
    std::snprintf(buf, sizeof buf, "[swarm] starting %d agents...  %.1f s", s_.robots, elapsed_s);
    return buf;
  }
  // The rate: over the last seconds while the run runs; at the end, over the whole
  // stepping (the world's own figures, else what this line saw of it).
  std::optional<double> per_s = rate_.per_s();
  if (last) {
    const auto w = run_folder::read_world_stats(dir_);
    const double wall = w ? w->wall_s : 0.0;
    if (wall > 0) per_s = static_cast<double>(w->steps) / wall;
    else if (first_ && elapsed_s - first_->first >= 0.5) {
      per_s = static_cast<double>(step_ - first_->second) / (elapsed_s - first_->first);
    }
  }
  const std::string rate = per_s ? std::to_string(std::lround(*per_s)) + " steps/s" : std::string("? steps/s");
  const auto eta = rate_.eta_s(static_cast<double>(steps_));
  const std::string eta_text = last ? std::string() : "  ETA " + (eta ? progress::duration_text(*eta) : std::string("?"));
  std::snprintf(buf, sizeof buf, "[swarm] step %lld/%lld (%.0f%%)  alive %d/%d  %s%s  %.1f s", step_, steps_,
                steps_ > 0 ? 100.0 * static_cast<double>(step_) / static_cast<double>(steps_) : 0.0, alive_, s_.robots,
                rate.c_str(), eta_text.c_str(), elapsed_s);
  return buf;
}

bool RunProgress::read() {
  const auto p = run_folder::read_progress(dir_);
  if (!p) return false;
  read_ = true;
  step_ = p->step;
  steps_ = p->steps;
  alive_ = p->alive;
  return true;
}

void RunProgress::tick(double elapsed_s) {
  if (read() && step_ > 0) {
    if (!first_) first_ = std::make_pair(elapsed_s, step_);
    rate_.add(elapsed_s, static_cast<double>(step_));
  }
  if (!authenticated_ && !told_) {
    // The run's first line, kept on a terminal too (the progress lines overwrite one another).
    std::fprintf(stderr, "[swarm] unauthenticated (--security off): any process of this host may join the run's DDS domain\n");
    told_ = true;
  }
  if (!due_.due(elapsed_s)) return;
  if (tty_) std::fprintf(stderr, "\r%s\033[K", line(elapsed_s, false).c_str());
  else std::fprintf(stderr, "%s\n", line(elapsed_s, false).c_str());
  std::fflush(stderr);
}

void RunProgress::finish(double elapsed_s) {
  read();
  if (tty_) std::fprintf(stderr, "\r%s\033[K\n", line(elapsed_s, true).c_str());
  else std::fprintf(stderr, "%s\n", line(elapsed_s, true).c_str());
  std::fflush(stderr);
}

nlohmann::json read_monitor_summary(const fs::path& dir, const scenario::Scenario& s) {
  nlohmann::json j = run_folder::read_summary(dir).value_or(nlohmann::json());
  if (!j.is_object()) {
    j = nlohmann::json::object();
    j["robots"] = s.robots;
    j["steps"] = s.steps;
    j["seed"] = s.seed;
    j["mode"] = scenario::to_string(s.mode);
    j["algorithm"] = scenario::to_string(s.algorithm);
    j["successful"] = false;
    // The monitor was killed before it wrote its summary (a second stop signal, or
    // it hung): what it had committed to its record, from its last monitor.state.
    std::ifstream in(run_folder::path(dir, run_folder::File::kMonitorState));
    nlohmann::json st;
    try {
      if (in >> st && st.is_object()) {
        j["steps_done"] = std::max<long long>(0, st.value("last_row_step", 0LL));
        j["samples"] = st.value("samples", 0);
        j["startup_s"] = st.value("startup_s", 0.0);
        j["world_wall_s"] = st.value("wall_s", 0.0);
        j["dropped_messages"] = st.value("dropped_messages", 0);
        if (st.contains("tracker")) {
          j["coherent"] = !st["tracker"].value("declared", false);
          j["disconnected_at"] = st["tracker"].value("declared_at", nlohmann::json(nullptr));
        }
        j["monitor_summary"] = false;  // these keys come from monitor.state; no run means
      }
    } catch (const std::exception&) {
    }
  }
  // How far the world got (its progress file), beside what the record holds (steps_done).
  if (const auto p = run_folder::read_progress(dir)) j["steps_reached"] = p->step;
  return j;
}

void merge_summary(nlohmann::json& j, const fs::path& dir, const LauncherFacts& f) {
  j["status"] = f.outcome.status;
  j["wall_s"] = f.wall_s;
  j["run_dir"] = dir.string();
  j["robot_program"] = f.robot_program;
  j["domain"] = f.domain;
  j["agent_processes"] = f.agent_processes;
  if (!f.agent_spawn.empty()) j["agent_spawn"] = f.agent_spawn;
  j["distributed"] = f.distributed;
  j["security"] = f.secure ? "on" : "off";
  j["authenticated"] = f.secure;  // false: any process on the host could have joined the run's DDS domain
  if (f.distributed) {
    j["local_ids"] = f.local_ids;
    j["host"] = f.host;
  }
  // The robots still alive at the last recorded sample.
  const auto metrics = read_last_metrics(run_folder::path(dir, run_folder::File::kMetrics));
  if (metrics.count("alive")) j["alive"] = static_cast<int>(metrics.at("alive"));
  j["agents_exited_early"] = f.agents_exited_early;
  j["cpu_latency_held"] = f.cpu_latency_held;
  j["monitor_restarts_by_launcher"] = f.monitor_restarts;
  j["process_orders_carried_out"] = f.process_orders;
  // Messages refused because they claimed what is not theirs, by topic: the
  // world's (commands, hellos), the monitor's (snapshots), this launcher's
  // (process orders) and the agents' (frames).
  const auto w = run_folder::read_world_stats(dir);
  nlohmann::json r = j.value("rejected_messages", nlohmann::json::object());
  if (w) r.update(nlohmann::json(w->rejected));
  r["swarm_process"] = f.rejected_process_orders;
  r["swarm_frame"] = agents_rejected_frames(run_folder::path(dir, run_folder::File::kAgentsLog));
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
    // How many agents said hello; a start-up that failed: how long it was waited
    // for (the monitor never saw a first step, so it has no start-up time).
    j["agents_joined"] = w->agents_joined;
    if (!w->startup_failure.empty()) {
      j["startup_s"] = w->startup_s;
      j["startup_failure"] = w->startup_failure;
    }
    j["world_cpu_share"] = run_folder::to_json(*w)["cpu_share"];
    // Lockstep: the world's CPU per agent it woke (a frame out, an answer in).
    const auto wakes = static_cast<double>(w->agent_wakes);
    j["agent_wakes"] = wakes;
    if (wakes > 0 && j.value("mode", "") == "lockstep") j["world_cpu_per_wake_us"] = w->cpu_s / wakes * 1e6;
    j["seed_determined"] = w->seed_determined;
  }
  if (!f.outcome.message.empty()) j["message"] = f.outcome.message;
}

void print_summary(const fs::path& dir, const nlohmann::json& j) {
  auto num = [&](const char* k) { return j.contains(k) ? j[k].dump() : std::string("?"); };
  // The robots' program: the algorithm of the built-in one, or the user's own program by name.
  const std::string program = j.value("robot_program", "robot_agent");
  const std::string drove = program == "robot_agent" ? j.value("algorithm", "?") : "program " + program;
  // A record behind the world (its monitor killed mid-queue) says how far the world got.
  const long long done = j.value("steps_done", -1LL), world = j.value("steps_reached", -1LL);
  const std::string reached = world > done && done >= 0 ? " recorded (the world reached " + std::to_string(world) + ")" : "";
  std::cout << "run " << dir.string() << ": " << j.value("status", "?") << ", " << num("steps_done") << " of "
            << num("steps") << " steps" << reached << ", " << num("robots") << " robots, " << drove << ", "
            << j.value("mode", "?") << ", seed " << num("seed")
            << (j.value("authenticated", true) ? "" : ", unauthenticated (--security off)") << "\n";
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
