// Integration tests of the monitor over real processes and real DDS: a monitor
// killed with SIGKILL mid-run and replaced with `monitor --resume` leaves a
// record that neither loses nor repeats a sample (and, in lockstep, equals an
// uninterrupted run's byte for byte); run.sqlite holds what metrics.csv holds;
// swarm_watch follows a run live and exits when it ends.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness.hpp"

namespace swarm::test {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split_nul(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == '\0') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

/// The process `name` (monitor, world_server) of the run in `run_dir` (0 if none yet).
pid_t process_of(const std::string& run_dir, const std::string& name) {
  for (pid_t pid : processes_with("--run-dir " + run_dir)) {
    const auto argv = split_nul(read_file("/proc/" + std::to_string(pid) + "/cmdline"));
    if (!argv.empty() && fs::path(argv[0]).filename() == name) return pid;
  }
  return 0;
}
pid_t monitor_of(const std::string& run_dir) { return process_of(run_dir, "monitor"); }

/// run.sqlite's events as "step,kind,robot,detail", in order.
std::vector<std::string> sqlite_events(const std::string& path) {
  std::vector<std::string> out;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return out;
  }
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "SELECT step, kind, robot, detail FROM events ORDER BY seq", -1, &st, nullptr);
  while (st && sqlite3_step(st) == SQLITE_ROW) {
    std::string row;
    for (int i = 0; i < 4; ++i) {
      const auto* t = sqlite3_column_text(st, i);
      // Appended in two steps: GCC 12 warns falsely (-Wrestrict, GCC bug 105329) on "literal" + std::string&&.
      if (i) row += ',';
      row += t ? reinterpret_cast<const char*>(t) : "";
    }
    out.push_back(row);
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

/// Starts `argv` with `env` added, output to `log`; it dies with this test.
pid_t spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env, const std::string& log) {
  std::vector<std::string> args = argv;
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  std::vector<std::string> envs = env;
  const pid_t pid = fork();
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    for (auto& e : envs) putenv(e.data());
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    execv(cargs[0], cargs.data());
    _exit(127);
  }
  return pid;
}

/// Runs `argv` to its end (killed after timeout_s); its exit code and output.
Result run_tool(const std::vector<std::string>& argv, const std::string& log, double timeout_s) {
  const pid_t pid = spawn(argv, {}, log);
  Result r;
  r.code = wait_swarm(pid, timeout_s);
  if (r.code == -1) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  r.out = read_file(log);
  return r;
}

int metrics_rows(const std::string& run_dir) {
  return static_cast<int>(read_csv(run_dir + "/metrics.csv").rows.size());
}

/// Every row of run.sqlite's samples table as text fields (NULL as "").
std::vector<std::vector<std::string>> sqlite_samples(const std::string& path, std::vector<std::string>& columns) {
  std::vector<std::vector<std::string>> rows;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    ADD_FAILURE() << "cannot open " << path;
    sqlite3_close(db);
    return rows;
  }
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, "SELECT * FROM samples ORDER BY step", -1, &st, nullptr), SQLITE_OK);
  for (int i = 0; st && i < sqlite3_column_count(st); ++i) columns.emplace_back(sqlite3_column_name(st, i));
  while (st && sqlite3_step(st) == SQLITE_ROW) {
    std::vector<std::string> row;
    for (int i = 0; i < sqlite3_column_count(st); ++i) {
      const auto* t = sqlite3_column_text(st, i);
      row.emplace_back(t ? reinterpret_cast<const char*>(t) : "");
    }
    rows.push_back(row);
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return rows;
}

/// run.sqlite's samples equal metrics.csv's rows: same columns, same steps,
/// integers equal, reals equal to the 6 significant digits the CSV keeps.
void expect_sqlite_equals_csv(const std::string& run_dir) {
  const auto csv = read_csv(run_dir + "/metrics.csv");
  std::vector<std::string> columns;
  const auto rows = sqlite_samples(run_dir + "/run.sqlite", columns);
  ASSERT_EQ(columns, csv.header);
  ASSERT_EQ(rows.size(), csv.rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const std::string& a = csv.rows[r][c];
      const std::string& b = rows[r][c];
      if (a.empty() || b.empty() || a == b) {
        EXPECT_EQ(a, b) << columns[c] << " at row " << r;
        continue;
      }
      const double x = std::stod(a), y = std::stod(b);
      EXPECT_NEAR(x, y, 1e-5 * std::max(1.0, std::abs(y))) << columns[c] << " at row " << r;
    }
  }
}

/// metrics.csv's steps: 0, interval, 2 interval, ... steps; no gap, no repeat; poses every `pose` steps.
void expect_continuous(const std::string& run_dir, long long steps, long long interval, long long pose) {
  const auto csv = read_csv(run_dir + "/metrics.csv");
  ASSERT_EQ(static_cast<long long>(csv.rows.size()), steps / interval + 1);
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    EXPECT_EQ(std::stoll(csv.rows[i][0]), static_cast<long long>(i) * interval) << "row " << i;
  }
  const auto poses = read_csv(run_dir + "/poses.csv");
  EXPECT_EQ(static_cast<long long>(poses.rows.size()), (steps / pose + 1) * 10);
}

TEST(MonitorResume, AKilledMonitorReplacedWithResumeLosesAndRepeatsNothing) {
  const auto dir = fresh_dir("monitor-resume");
  const std::string run = dir + "/run";
  const long long steps = 200000, interval = 1000;
  // Snapshots every 500 steps: the world's replay of its last 200 then spans
  // 100,000 steps, a margin beyond the dead monitor's lease on a loaded host.
  const std::vector<std::string> common = {"run", "--robots", "10", "--steps", std::to_string(steps), "--seed", "4",
                                           "--set", "sample_interval=" + std::to_string(interval), "--set",
                                           "check_interval=500", "--quiet"};
  auto with_out = [&](const std::string& out) {
    auto args = common;
    args.insert(args.end(), {"--out", out});
    return args;
  };
  const pid_t launcher = start_swarm(with_out(run), dir);
  ASSERT_TRUE(eventually([&] { return metrics_rows(run) >= 20; }, 120.0)) << read_file(dir + "/launcher.err");
  const pid_t monitor = monitor_of(run);
  ASSERT_GT(monitor, 0);
  ASSERT_EQ(kill(monitor, SIGKILL), 0);
  const int rows_at_kill = metrics_rows(run);
  EXPECT_LT(rows_at_kill, static_cast<int>(steps / interval)) << "killed mid-run";
  // The launcher restarts its monitor with --resume; the run completes.
  const int code = wait_swarm(launcher, 240.0);
  EXPECT_EQ(code, 0) << read_file(dir + "/launcher.err") << read_file(run + "/logs/monitor.log");

  expect_continuous(run, steps, interval, 500);  // pose_interval follows check_interval
  expect_sqlite_equals_csv(run);
  const auto events = read_file(run + "/events.csv");
  EXPECT_NE(events.find("monitor_restarted"), std::string::npos);
  EXPECT_EQ(events.find("monitor_gap"), std::string::npos) << "no snapshot was missed";
  const auto j = nlohmann::json::parse(read_file(run + "/summary.json"));
  EXPECT_EQ(j["monitor_restarts"], 1);
  EXPECT_EQ(j["monitor_restarts_by_launcher"], 1);
  EXPECT_EQ(j["completed"], true);
  EXPECT_EQ(j["samples"], steps / interval + 1);

  // Lockstep runs repeat exactly: the patched-up record is the record of an
  // uninterrupted run with the same seed.
  const std::string again = dir + "/again";
  const auto r = run_swarm(with_out(again));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_file(run + "/metrics.csv"), read_file(again + "/metrics.csv"));
  EXPECT_EQ(read_file(run + "/poses.csv"), read_file(again + "/poses.csv"));
  const auto other = nlohmann::json::parse(read_file(again + "/summary.json"));
  EXPECT_EQ(j["means"], other["means"]) << "the run means survive the restart";
  EXPECT_TRUE(eventually([&] { return processes_with(dir).empty(); }, 10.0));
}

TEST(MonitorRecord, RunFailedReachesEventsCsvAndSqlite) {
  // The world dies mid-run: the launcher fails the run, and the monitor (the
  // record's only writer) adds run_failed to events.csv and run.sqlite alike.
  const auto dir = fresh_dir("monitor-run-failed");
  const std::string run = dir + "/run";
  const pid_t launcher = start_swarm({"run", "--robots", "6", "--steps", "400000", "--seed", "5", "--set",
                                      "sample_interval=1000", "--quiet", "--out", run},
                                     dir);
  ASSERT_TRUE(eventually([&] { return metrics_rows(run) >= 3; }, 120.0)) << read_file(dir + "/launcher.err");
  const pid_t world = process_of(run, "world_server");
  ASSERT_GT(world, 0);
  ASSERT_EQ(kill(world, SIGKILL), 0);
  EXPECT_EQ(wait_swarm(launcher, 120.0), 1) << read_file(dir + "/launcher.err");
  const auto j = nlohmann::json::parse(read_file(run + "/summary.json"));
  EXPECT_EQ(j["status"], "failed");
  const auto csv = events_of(run);
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back().kind, "run_failed");
  EXPECT_EQ(csv.back().step, j["steps_done"].get<long long>());
  EXPECT_NE(csv.back().detail.find("world_server exited with code"), std::string::npos) << csv.back().detail;
  const auto db = sqlite_events(run + "/run.sqlite");
  ASSERT_EQ(db.size(), csv.size()) << "every row of events.csv is in run.sqlite";
  EXPECT_EQ(db.back(), std::to_string(csv.back().step) + ",run_failed,-1," + csv.back().detail);
  EXPECT_TRUE(eventually([&] { return processes_with(dir).empty(); }, 10.0));
}

TEST(MonitorRecord, SqliteHoldsWhatTheCsvFilesHold) {
  const auto dir = fresh_dir("monitor-sqlite");
  // A group algorithm: the optional columns, some of them empty at times, are in both.
  const auto r = run_swarm({"run", "--robots", "9", "--steps", "6000", "--set", "algorithm=concentric", "--set",
                            "sample_interval=500", "--out", dir, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  expect_sqlite_equals_csv(dir);
  const auto csv = read_csv(dir + "/metrics.csv");
  EXPECT_GE(csv.column("mindist_0_1_baseline"), 0);
  EXPECT_GE(csv.column("group2_distance"), 0);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2((dir + "/run.sqlite").c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  auto count = [&](const char* sql) {
    sqlite3_stmt* st = nullptr;
    sqlite3_prepare_v2(db, sql, -1, &st, nullptr);
    long long n = -1;
    if (st && sqlite3_step(st) == SQLITE_ROW) n = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    return n;
  };
  EXPECT_EQ(count("SELECT count(*) FROM poses"), static_cast<long long>(read_csv(dir + "/poses.csv").rows.size()));
  EXPECT_EQ(count("SELECT count(*) FROM events"), static_cast<long long>(read_csv(dir + "/events.csv").rows.size()));
  EXPECT_EQ(count("SELECT count(*) FROM scenario WHERE key = 'yaml' AND value LIKE '%algorithm: concentric%'"), 1);
  sqlite3_close(db);
}

TEST(SwarmWatch, FollowsARunAndExitsWhenItEnds) {
  const auto dir = fresh_dir("swarm-watch");
  const std::string run = dir + "/run";
  const pid_t launcher = start_swarm({"run", "--robots", "8", "--steps", "100000", "--set", "algorithm=localisation",
                                      "--set", "sample_interval=2000", "--out", run, "--quiet"},
                                     dir);
  ASSERT_TRUE(eventually([&] { return fs::exists(run + "/dds/domain"); }, 30.0));
  const pid_t watch = spawn({bin_dir() + "/swarm_watch", run, "--timeout", "60"}, {}, dir + "/watch.out");
  ASSERT_EQ(wait_swarm(launcher, 240.0), 0) << read_file(dir + "/launcher.err");
  int status = 0;
  const bool done = eventually([&] { return waitpid(watch, &status, WNOHANG) == watch; }, 30.0);
  if (!done) {
    kill(watch, SIGKILL);
    waitpid(watch, nullptr, 0);
  }
  const auto out = read_file(dir + "/watch.out");
  ASSERT_TRUE(done) << out;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  // Not a terminal: one line per sample it saw, then how the run ended.
  EXPECT_NE(out.find("step 100000/100000 (100%)"), std::string::npos) << out;
  EXPECT_NE(out.find("insider_share"), std::string::npos) << out;
  EXPECT_NE(out.find(": completed\n"), std::string::npos) << out;
  // The run's events stream by as lines of their own.
  EXPECT_NE(out.find("event step 100000 run_completed"), std::string::npos) << out;
  // A watcher of a finished run answers at once.
  const auto late = run_tool({bin_dir() + "/swarm_watch", run, "--timeout", "10"}, dir + "/watch-late.out", 30.0);
  EXPECT_EQ(late.code, 0) << late.out;
  EXPECT_NE(late.out.find("completed"), std::string::npos) << late.out;
}

}  // namespace
}  // namespace swarm::test
