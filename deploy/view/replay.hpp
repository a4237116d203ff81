// swarm view's records side: a run folder's scenario, and a finished (or
// running) run's samples, poses and events from run.sqlite, as JSON.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace swarm::view {

/// What the page draws a run with: robots, radio range, body radius, obstacles,
/// beacon, algorithm, beta, noise, seed, steps, intervals. Throws on a bad scenario.
nlohmann::json scenario_json(const std::string& run_dir);

/// True when the launcher has finished with the run (summary.json with a status).
bool finished(const std::string& run_dir);

/// run.sqlite's samples (columns and rows), poses (per sampled step, one row per
/// robot: id, x, y, theta, state, red, group, degree, alive, beta, delivered_component) and events.
/// Throws when run.sqlite cannot be read.
nlohmann::json replay_json(const std::string& run_dir);

}  // namespace swarm::view
