// The files the world writes into its run folder besides the DDS traffic:
// `progress` (for the launcher's progress line) and `world_stats.json` (the
// world's own account of the stepping phase, for the summary), in the formats
// of common/run_folder.hpp.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <string>

#include "common/run_folder.hpp"
#include "world_server/core/world.hpp"

namespace swarm::world {

/// This process's CPU time, seconds.
double process_cpu_s();
/// Wall time, seconds since the epoch.
double epoch_now();

/// RUN_DIR/progress: "step steps alive", replaced at most every 250 ms.
class Progress {
 public:
  explicit Progress(std::string dir) : dir_(std::move(dir)) {}
  void maybe_write(std::int64_t step, std::int64_t steps, int alive, bool force = false);

 private:
  std::string dir_;
  std::chrono::steady_clock::time_point last_{};
};

/// The stepping phase's figures (RUN_DIR/world_stats.json: run_folder::write_world_stats).
using run_folder::WorldStats;

/// Makes RUN_DIR/dds/world_ready (empty) once every participant of the world
/// exists: the launcher starts the monitor and the agents only then, so that
/// their first discovery message finds the world listening (one that comes
/// before is dropped, and heard again only after most of its sender's lease).
/// Nothing when run_dir is empty or has no dds folder.
void write_world_ready(const std::string& run_dir);

}  // namespace swarm::world
