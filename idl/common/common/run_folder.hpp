// The run folder, in one place: every file and folder a run writes (its name,
// who writes it, who reads it, what it holds), and the formats of the files
// that carry something from one process to another: summary.json (written
// only through write_summary), progress and world_stats.json. The record's
// own files (metrics.csv, poses.csv, events.csv, run.sqlite, monitor.state)
// are the monitor's (monitor/core/recorder.cpp, run_state.cpp); this table
// names them. The README's table of the run folder lists exactly these entries
// (run_folder_test checks it).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::run_folder {

namespace fs = std::filesystem;

// X(id, path in the folder, written by, read by)
#define SWARM_RUN_FILES(X)                                                                         \
  X(kScenario, "scenario.yaml", "launcher", "world, monitor, agents, swarm fault, swarm view")     \
  X(kMetrics, "metrics.csv", "monitor", "launcher (alive), sweep, evolve, reports")                \
  X(kPoses, "poses.csv", "monitor", "sweep, reports")                                              \
  X(kEvents, "events.csv", "monitor (and the launcher's last row)", "reports, swarm view")         \
  X(kSummary, "summary.json", "monitor (its part), then the launcher",                             \
    "sweep, evolve, watch, view")                                                                  \
  X(kSqlite, "run.sqlite", "monitor", "swarm view, queries")                                       \
  X(kMonitorState, "monitor.state", "monitor", "monitor (--resume), launcher")                     \
  X(kWorldStats, "world_stats.json", "world", "launcher")                                          \
  X(kProgress, "progress", "world", "launcher, the hosts' launcher")                               \
  X(kLauncherLock, "launcher.lock", "launcher", "launcher")                                        \
  X(kAgentExits, "agent_exits", "launcher", "world")                                               \
  X(kLogs, "logs", "every process", "users")                                                       \
  X(kWorldLog, "logs/world.log", "world", "launcher (messages)")                                   \
  X(kMonitorLog, "logs/monitor.log", "monitor", "users")                                           \
  X(kAgentsLog, "logs/agents.log", "agents", "launcher (first error, rejected frames)")            \
  X(kLauncherLog, "logs/launcher.log", "launcher", "users")                                        \
  X(kExportLog, "logs/export.log", "swarm export", "users")                                        \
  X(kHostsLog, "logs/hosts.log", "launcher (--hosts, --slurm)", "users")                           \
  X(kMcap, "run.mcap", "swarm export (record_mcap)", "Foxglove")                                   \
  X(kDds, "dds", "launcher", "every process")                                                      \
  X(kDomain, "dds/domain", "launcher", "swarm fault, swarm view")                                  \
  X(kWorldXml, "dds/world.xml", "launcher", "world (CYCLONEDDS_URI)")                              \
  X(kMonitorXml, "dds/monitor.xml", "launcher", "monitor (CYCLONEDDS_URI)")                        \
  X(kAgentXml, "dds/agent.xml", "launcher (shard k > 0: dds/agent-k.xml)", "agents")               \
  X(kWatchXml, "dds/watch.xml", "launcher", "swarm watch, swarm fault, swarm view")                \
  X(kDistributed, "dds/distributed.json", "launcher (--distributed)", "swarm agents, swarm fault") \
  X(kSecret, "dds/secret", "launcher", "swarm fault, swarm agents")                                \
  X(kWorldReady, "dds/world_ready", "world (its participants exist)", "launcher, monitor (--after)") \
  X(kSecurity, "security", "launcher (DDS Security)", "every process")                             \
  X(kHosts, "hosts.json", "launcher (--hosts, --slurm)", "users")                                  \
  X(kFloor, "floor.json", "swarm_floor (the in-process engine)", "bench.sh")                       \
  X(kSweepLog, "sweep.log", "swarm sweep (the run's own output)", "users")                         \
  X(kEvolveLog, "launcher.log", "swarm evolve (the run's own output)", "users")

enum class File {
#define SWARM_RUN_FILE_ID(id, name, writer, readers) id,
  SWARM_RUN_FILES(SWARM_RUN_FILE_ID)
#undef SWARM_RUN_FILE_ID
};

struct Entry {
  File file;
  std::string_view name;     ///< the path inside the run folder
  std::string_view writer;   ///< who writes it
  std::string_view readers;  ///< who reads it
};

/// Every entry of a run folder, in the README's order.
const std::vector<Entry>& entries();
/// The path of `f` inside the folder ("logs/world.log").
std::string_view name(File f);
/// DIR/name(f).
fs::path path(const fs::path& dir, File f);
/// The Cyclone configuration of shard `shard`'s agents: DIR/dds/agent.xml, agent-1.xml, ...
fs::path agent_xml(const fs::path& dir, int shard);

// --- summary.json: the run's outcome -------------------------------------

/// Writes `j` as DIR/summary.json, whole or not at all: beside, then renamed (a
/// full disk leaves the previous summary or none). The only writer of
/// summary.json. Throws std::runtime_error("cannot write DIR/summary.json: no
/// space left on device"), as text_file::write_atomic.
void write_summary(const fs::path& dir, const nlohmann::json& j);
/// DIR/summary.json when it is a JSON object, else nothing (absent, cut short).
std::optional<nlohmann::json> read_summary(const fs::path& dir);
/// A summary the launcher finished (it has the run's `status`, a string).
bool finished(const nlohmann::json& summary);

// --- progress: how far the world got --------------------------------------

struct Progress {
  std::int64_t step = 0;
  std::int64_t steps = 0;
  int alive = 0;
};
/// "step steps alive\n"
std::string progress_text(const Progress& p);
/// Replaces DIR/progress (whole or not at all); false when it could not.
bool write_progress(const fs::path& dir, const Progress& p);
std::optional<Progress> read_progress(const fs::path& dir);

// --- world_stats.json: the world's account of its run ----------------------

struct WorldStats {
  std::int64_t steps = 0;
  double wall_s = 0.0;  ///< the stepping phase's wall time
  double cpu_s = 0.0;   ///< the world's CPU over the stepping phase
  std::uint64_t agent_wakes = 0;
  std::map<std::string, std::uint64_t> rejected;  ///< messages rejected, by topic
  bool seed_determined = false;
  double startup_s = 0.0;       ///< launch to the first step, or to the start-up's failure
  int agents_joined = 0;        ///< robots that said hello
  std::string startup_failure;  ///< why the start-up failed, one line ("" when it did not)
};
nlohmann::json to_json(const WorldStats& w);
/// Writes DIR/world_stats.json, whole or not at all; false when it could not.
bool write_world_stats(const fs::path& dir, const WorldStats& w);
/// DIR/world_stats.json (nothing when absent or unreadable).
std::optional<WorldStats> read_world_stats(const fs::path& dir);

/// Writes `text` to `p` beside, then renames it over `p`; false (and nothing
/// left beside) when a byte could not be written.
bool replace_file(const fs::path& p, const std::string& text);

}  // namespace swarm::run_folder
