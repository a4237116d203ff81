// The monitor's recording rules (monitor/core/recording.hpp) without DDS and
// without a clock: snapshots and the time are handed in as the pump would.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "monitor/core/recording.hpp"

namespace swarm::monitor {
namespace {

namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("swarm-recording-test-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> kinds_in_events_csv(const std::string& dir) {
  std::ifstream in(dir + "/events.csv");
  std::vector<std::string> kinds;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const auto a = line.find(',');
    kinds.push_back(line.substr(a + 1, line.find(',', a + 1) - a - 1));
  }
  return kinds;
}

std::vector<std::string> kinds_in_sqlite(const std::string& dir) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2((dir + "/run.sqlite").c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, "SELECT kind FROM events ORDER BY seq", -1, &st, nullptr), SQLITE_OK);
  std::vector<std::string> kinds;
  while (st && sqlite3_step(st) == SQLITE_ROW) kinds.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)));
  sqlite3_finalize(st);
  sqlite3_close(db);
  return kinds;
}

scenario::Scenario small(scenario::Mode mode = scenario::Mode::kLockstep) {
  scenario::Scenario s;
  s.robots = 3;
  s.steps = 1000;
  s.sample_interval = 100;
  s.check_interval = 100;
  s.cadence = 10;
  s.coherence_cadences = 10;  // declared after 100 steps disconnected
  s.mode = mode;
  return s;
}

/// Three robots in a line, `gap` apart (connected when gap < comm_range).
Snapshot snap(std::int64_t step, double gap = 10.0, bool final = false, double wall_s = 0.0) {
  Snapshot sn;
  sn.step = step;
  sn.final = final;
  sn.wall_s = wall_s;
  for (int i = 0; i < 3; ++i) {
    RobotSample r;
    r.robot = i;
    r.position = {gap * i, 0.0};
    r.alive = true;
    sn.robots.push_back(r);
  }
  return sn;
}

Recording::Options opts(const std::string& dir) { return {dir, false, 42, 180.0, 10.0}; }

std::vector<std::string> kinds(const Recorded& r) {
  std::vector<std::string> k;
  for (const auto& e : r.events) k.push_back(e.kind);
  return k;
}

TEST(Recording, AConnectedRunToItsLastStepIsCompletedCoherentAndSuccessful) {
  const auto dir = fresh_dir("complete");
  const auto s = small();
  Recording rec(s, opts(dir));
  for (std::int64_t k = 0; k <= 1000; k += 100) {
    const auto r = rec.on_snapshot(snap(k, 10.0, k == 1000), 0.1 * static_cast<double>(k));
    ASSERT_TRUE(r.row.has_value()) << k;
    EXPECT_EQ(r.row->step, k);
  }
  EXPECT_TRUE(rec.finished());
  EXPECT_EQ(rec.status(false), "completed");
  EXPECT_EQ(rec.exit_code(false), 0);
  const auto j = nlohmann::json::parse(rec.summary(7));
  EXPECT_TRUE(j["completed"].get<bool>());
  EXPECT_TRUE(j["coherent"].get<bool>());
  EXPECT_TRUE(j["successful"].get<bool>());
  EXPECT_TRUE(j["disconnected_at"].is_null());
  EXPECT_EQ(j["steps_done"], 1000);
  EXPECT_EQ(j["samples"], 11);
  EXPECT_EQ(j["rejected_messages"]["swarm_snapshot"], 7);
  EXPECT_FALSE(j["world_lost"].get<bool>());
}

TEST(Recording, SummaryHasExactlyItsKeys) {
  const auto dir = fresh_dir("keys");
  Recording rec(small(), opts(dir));
  rec.on_snapshot(snap(0), 0.0);
  rec.write_summary(0);
  const auto j = nlohmann::json::parse(read(dir + "/summary.json"));
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  const std::set<std::string> want = {"rejected_messages", "robots", "steps", "steps_done", "seed", "mode",
                                      "algorithm", "completed", "coherent", "successful", "disconnected_at",
                                      "samples", "startup_s", "world_wall_s", "dropped_messages", "agent_wakes",
                                      "world_lost", "monitor_restarts", "metrics_columns", "means"};
  EXPECT_EQ(keys, want);
  EXPECT_EQ(j["metrics_columns"].get<std::string>().rfind("step,", 0), 0u);
  EXPECT_TRUE(j["means"].contains("rows"));
  // Realtime adds the real-time factor once steps were done on the world's wall clock.
  const auto dir2 = fresh_dir("keys-rt");
  Recording rt(small(scenario::Mode::kRealtime), opts(dir2));
  rt.on_snapshot(snap(0, 10.0, false, 0.0), 0.0);
  rt.on_snapshot(snap(100, 10.0, false, 1.0), 1.0);
  EXPECT_TRUE(nlohmann::json::parse(rt.summary(0)).contains("real_time_factor"));
}

TEST(Recording, ADisconnectedRunIsDeclaredOnceAndIsNeitherCoherentNorSuccessful) {
  const auto dir = fresh_dir("disconnected");
  Recording rec(small(), opts(dir));
  std::vector<std::string> seen;
  for (std::int64_t k = 0; k <= 1000; k += 100) {
    for (const auto& kind : kinds(rec.on_snapshot(snap(k, k < 300 ? 10.0 : 500.0, k == 1000), 0.0))) seen.push_back(kind);
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), "disconnection_declared"), 1);
  const auto j = nlohmann::json::parse(rec.summary(0));
  EXPECT_TRUE(j["completed"].get<bool>());
  EXPECT_FALSE(j["coherent"].get<bool>());
  EXPECT_FALSE(j["successful"].get<bool>());
  ASSERT_FALSE(j["disconnected_at"].is_null());
  EXPECT_GE(j["disconnected_at"].get<std::int64_t>(), 300);
}

TEST(Recording, WorldLostOnlyAfterTheQueuedSnapshotsAndTheGrace) {
  const auto dir = fresh_dir("lost");
  Recording rec(small(), opts(dir));
  rec.on_snapshot(snap(0), 1.0);
  EXPECT_TRUE(kinds(rec.after_wait(2.0, false, true)).empty());
  // Unmatched, but within the grace of 10 s.
  EXPECT_TRUE(kinds(rec.after_wait(8.0, false, false)).empty());
  // Long unmatched, but snapshots are still queued: they are recorded, the world is not lost.
  EXPECT_TRUE(kinds(rec.after_wait(30.0, true, false)).empty());
  EXPECT_TRUE(rec.on_snapshot(snap(100), 30.5).row.has_value());
  EXPECT_TRUE(rec.on_snapshot(snap(200), 30.6).row.has_value());
  EXPECT_FALSE(rec.finished());
  // The queue is empty and the world still away: lost, at the last recorded row.
  const auto r = rec.after_wait(31.0, false, false);
  ASSERT_EQ(kinds(r), std::vector<std::string>{"world_lost"});
  EXPECT_EQ(r.events[0].step, 200);
  EXPECT_TRUE(rec.finished());
  EXPECT_EQ(rec.status(false), "world_lost");
  EXPECT_EQ(rec.exit_code(false), 4);
  EXPECT_FALSE(rec.on_snapshot(snap(300), 32.0).row.has_value());
  const auto j = nlohmann::json::parse(rec.summary(0));
  EXPECT_TRUE(j["world_lost"].get<bool>());
  EXPECT_FALSE(j["completed"].get<bool>());
  EXPECT_EQ(j["steps_done"], 200);
  // Committed: events.csv and run.sqlite both hold it.
  EXPECT_EQ(kinds_in_events_csv(dir).back(), "world_lost");
  EXPECT_EQ(kinds_in_sqlite(dir).back(), "world_lost");
}

TEST(Recording, AMatchedWorldIsNotLostHoweverLongItIsQuiet) {
  const auto dir = fresh_dir("quiet");
  Recording rec(small(), opts(dir));
  rec.on_snapshot(snap(0), 0.0);
  for (double t = 5.0; t < 100.0; t += 5.0) EXPECT_TRUE(kinds(rec.after_wait(t, false, true)).empty());
  EXPECT_FALSE(rec.finished());
}

TEST(Recording, NoWorldWithinTheTimeout) {
  const auto dir = fresh_dir("noworld");
  Recording rec(small(), opts(dir));
  rec.after_wait(179.0, false, false);
  EXPECT_FALSE(rec.finished());
  EXPECT_EQ(rec.status(true), "stopped");
  rec.after_wait(181.0, false, false);
  EXPECT_TRUE(rec.no_world());
  EXPECT_TRUE(rec.finished());
  EXPECT_EQ(rec.status(false), "no_world");
  EXPECT_EQ(rec.exit_code(false), 3);
}

TEST(Recording, RealtimeMonitorBehindThenCaughtUp) {
  const auto dir = fresh_dir("behind");
  Recording rec(small(scenario::Mode::kRealtime), opts(dir));
  EXPECT_TRUE(kinds(rec.on_snapshot(snap(0, 10.0, false, 0.0), 0.0)).empty());
  // The world stepped 1 s of wall time; we read it 4 s later: 4 s behind, not yet.
  EXPECT_TRUE(kinds(rec.on_snapshot(snap(100, 10.0, false, 1.0), 5.0)).empty());
  auto r = rec.on_snapshot(snap(200, 10.0, false, 2.0), 8.0);  // 6 s behind
  ASSERT_EQ(kinds(r), std::vector<std::string>{"monitor_behind"});
  EXPECT_EQ(r.events[0].step, 200);
  EXPECT_EQ(r.events[0].detail, "recording 6.0 s behind the world");
  EXPECT_TRUE(kinds(rec.on_snapshot(snap(300, 10.0, false, 5.0), 11.0)).empty());  // still 6 s: said once
  EXPECT_TRUE(kinds(rec.on_snapshot(snap(400, 10.0, false, 8.0), 11.0)).empty());  // 3 s: not below half yet
  r = rec.on_snapshot(snap(500, 10.0, false, 10.0), 12.0);                         // 2 s
  ASSERT_EQ(kinds(r), std::vector<std::string>{"monitor_caught_up"});
  // Lockstep never says so.
  const auto dir2 = fresh_dir("behind-lockstep");
  Recording ls(small(), opts(dir2));
  ls.on_snapshot(snap(0, 10.0, false, 0.0), 0.0);
  EXPECT_TRUE(kinds(ls.on_snapshot(snap(100, 10.0, false, 0.0), 100.0)).empty());
}

TEST(Recording, AResumedRecordSkipsWhatItHasAndNamesAGap) {
  const auto dir = fresh_dir("resume");
  const auto s = small();
  {
    Recording rec(s, opts(dir));
    rec.on_snapshot(snap(0), 0.0);
    rec.on_snapshot(snap(100), 0.0);
  }
  auto o = opts(dir);
  o.resume = true;
  Recording rec(s, o);
  EXPECT_TRUE(rec.resumed());
  EXPECT_FALSE(rec.already_complete());
  EXPECT_EQ(rec.expected_first(), 200);
  EXPECT_EQ(rec.state().resumes, 1);
  EXPECT_EQ(kinds_in_events_csv(dir).back(), "monitor_restarted");
  EXPECT_FALSE(rec.on_snapshot(snap(100), 0.0).row.has_value());  // replayed: already recorded
  const auto r = rec.on_snapshot(snap(400), 0.0);
  EXPECT_EQ(kinds(r), std::vector<std::string>{"monitor_gap"});
  EXPECT_TRUE(r.row.has_value());
  EXPECT_EQ(nlohmann::json::parse(rec.summary(0))["monitor_restarts"], 1);
}

TEST(Recording, AddEventReachesEventsCsvAndRunSqlite) {
  const auto dir = fresh_dir("add");
  const auto s = small();
  {
    Recording rec(s, opts(dir));
    rec.on_snapshot(snap(0), 0.0);
    rec.on_snapshot(snap(100), 0.0);
  }
  const auto metrics_before = read(dir + "/metrics.csv");
  add_event(s, dir, {100, "run_failed", -1, "world_server exited with code 1, see world.log"});
  EXPECT_EQ(kinds_in_events_csv(dir).back(), "run_failed");
  EXPECT_EQ(kinds_in_sqlite(dir).back(), "run_failed");
  EXPECT_EQ(kinds_in_events_csv(dir), kinds_in_sqlite(dir));
  EXPECT_NE(read(dir + "/events.csv").find("100,run_failed,-1,\"world_server exited with code 1, see world.log\""),
            std::string::npos);
  EXPECT_EQ(read(dir + "/metrics.csv"), metrics_before);
  // A folder whose monitor never recorded a snapshot gets a record with this row alone.
  const auto empty = fresh_dir("add-empty");
  add_event(s, empty, {0, "run_failed", -1, "could not start"});
  EXPECT_EQ(kinds_in_events_csv(empty), std::vector<std::string>{"run_failed"});
  EXPECT_EQ(kinds_in_sqlite(empty), std::vector<std::string>{"run_failed"});
}

}  // namespace
}  // namespace swarm::monitor
