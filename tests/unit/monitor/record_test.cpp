// The record of a run (CSV files, run.sqlite, the state file) and its
// resumption after a crash: cut back to the last committed snapshot, carried
// on, it equals a record that was never interrupted.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "monitor/core/recorder.hpp"
#include "monitor/core/run_state.hpp"

namespace swarm::monitor {
namespace {

namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("swarm-record-test-" + name + "-" + std::to_string(getpid()));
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

/// Every row of a table as text, ordered by its key (NULL as "NULL").
std::vector<std::string> table(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  std::vector<std::string> rows;
  while (st && sqlite3_step(st) == SQLITE_ROW) {
    std::string row;
    for (int i = 0; i < sqlite3_column_count(st); ++i) {
      const auto* t = sqlite3_column_text(st, i);
      row += (t ? reinterpret_cast<const char*>(t) : "NULL") + std::string("|");
    }
    rows.push_back(row);
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return rows;
}

const MeasureSet kMeasures{true, 3, false};

std::vector<RobotSample> robots_at(int k) {
  std::vector<RobotSample> rs(4);
  for (int i = 0; i < 4; ++i) {
    rs[static_cast<std::size_t>(i)].robot = i;
    rs[static_cast<std::size_t>(i)].position = {10.0 * i + 0.25 * k, 3.0 * k};
    rs[static_cast<std::size_t>(i)].group = i % 3;
    rs[static_cast<std::size_t>(i)].beta = 2.0;
  }
  return rs;
}

MetricsRow row_at(int k) {
  MetricsRow r;
  r.step = 100 * k;
  r.robots = 4;
  r.alive = 4;
  r.area = 1000.0 + k;
  r.progress = 1.5 * k;
  r.group_distance = {1.0 * k, 2.0, kNoValue};
  r.group_distance_sd = {0.0, 0.5, kNoValue};
  r.mindist.assign(9, 3.0 + k);
  r.mindist_baseline.assign(9, 3.0);
  return r;
}

Recorder::Options options(const std::string& dir, bool resume) {
  return {dir, kMeasures, {{"yaml", "robots: 4\n"}, {"run_id", dir}}, resume};
}

/// Records snapshot k: an event, and a sample every other snapshot.
void record(Recorder& rec, MonitorState& st, int k) {
  rec.event(EventRow{100 * k, "tick", k % 4, "snapshot \"" + std::to_string(k) + "\", with a comma"});
  if (k % 2 == 0) {
    rec.sample(row_at(k));
    rec.poses(100 * k, robots_at(k));
    st.last_row_step = 100 * k;
    st.last_pose_step = 100 * k;
    ++st.samples;
  }
  st.snapshot_step = 100 * k;
}

TEST(Recorder, FreshRecordHasHeadersAndMatchingDatabase) {
  const auto dir = fresh_dir("fresh");
  MonitorState st;
  {
    Recorder rec(options(dir, false));
    EXPECT_FALSE(rec.restored());
    for (int k = 0; k < 3; ++k) {
      record(rec, st, k);
      rec.commit(st);
    }
  }
  const auto metrics = read(dir + "/metrics.csv");
  EXPECT_EQ(metrics.substr(0, metrics.find('\n')), Recorder(options(fresh_dir("other"), false)).metrics_header());
  EXPECT_EQ(read(dir + "/poses.csv").substr(0, 100).find("step,robot,x,y,theta,state,red,group,insider,outsider,degree,alive,beta,delivered_component"), 0u);
  // Two samples (k = 0, 2), 8 poses, 3 events.
  EXPECT_EQ(table(dir + "/run.sqlite", "SELECT step, area, progress, group2_distance FROM samples ORDER BY step"),
            (std::vector<std::string>{"0|1000.0|0.0|NULL|", "200|1002.0|3.0|NULL|"}));
  EXPECT_EQ(table(dir + "/run.sqlite", "SELECT count(*) FROM poses").front(), "8|");
  EXPECT_EQ(table(dir + "/run.sqlite", "SELECT seq, step, kind, robot, detail FROM events ORDER BY seq").back(),
            "2|200|tick|2|snapshot \"2\", with a comma|");
  EXPECT_EQ(table(dir + "/run.sqlite", "SELECT value FROM scenario WHERE key = 'yaml'").front(), "robots: 4\n|");
  // The CSV leaves the empty group's field empty.
  EXPECT_NE(metrics.find(",,"), std::string::npos);
  const auto saved = load_state(state_path(dir));
  ASSERT_TRUE(saved);
  EXPECT_EQ(saved->snapshot_step, 200);
  EXPECT_EQ(saved->marks.metrics_bytes, fs::file_size(dir + "/metrics.csv"));
  EXPECT_EQ(saved->marks.events, 3);
}

TEST(Recorder, ResumedAfterACrashEqualsAnUninterruptedRecord) {
  const auto whole = fresh_dir("whole");
  {
    MonitorState st;
    Recorder rec(options(whole, false));
    for (int k = 0; k < 8; ++k) {
      record(rec, st, k);
      rec.commit(st);
    }
  }
  for (int crash_after : {0, 3, 4}) {
    const auto dir = fresh_dir("crash" + std::to_string(crash_after));
    std::string committed_state;
    {
      MonitorState st;
      Recorder rec(options(dir, false));
      for (int k = 0; k <= crash_after; ++k) {
        record(rec, st, k);
        rec.commit(st);
      }
      committed_state = read(state_path(dir));
      // The next snapshot reaches the files and the database, but the crash
      // comes before its state is saved: simulated by putting the last
      // committed state back after the commit.
      record(rec, st, crash_after + 1);
      rec.commit(st);
      // And half of the one after: rows written, nothing committed.
      record(rec, st, crash_after + 2);
    }
    std::ofstream(state_path(dir)) << committed_state;
    {
      Recorder rec(options(dir, true));
      ASSERT_TRUE(rec.restored());
      MonitorState st = *rec.restored();
      EXPECT_EQ(st.snapshot_step, 100 * crash_after);
      for (int k = crash_after + 1; k < 8; ++k) {
        record(rec, st, k);
        rec.commit(st);
      }
    }
    for (const char* f : {"/metrics.csv", "/poses.csv", "/events.csv"}) {
      EXPECT_EQ(read(dir + f), read(whole + f)) << f << " after a crash after snapshot " << crash_after;
    }
    for (const char* q : {"SELECT * FROM samples ORDER BY step", "SELECT * FROM poses ORDER BY step, robot",
                          "SELECT * FROM events ORDER BY seq"}) {
      EXPECT_EQ(table(dir + "/run.sqlite", q), table(whole + "/run.sqlite", q)) << q;
    }
  }
}

TEST(Recorder, ResumeWithoutAStateStartsAfresh) {
  const auto dir = fresh_dir("nostate");
  std::ofstream(dir + "/metrics.csv") << "old,content\n1,2\n";
  Recorder rec(options(dir, true));
  EXPECT_FALSE(rec.restored());
  MonitorState st;
  rec.commit(st);
  EXPECT_EQ(read(dir + "/metrics.csv"), rec.metrics_header() + "\n");
}

TEST(Recorder, ResumeRefusesOtherColumnsAndShortFiles) {
  const auto dir = fresh_dir("refuse");
  {
    MonitorState st;
    Recorder rec(options(dir, false));
    record(rec, st, 0);
    rec.commit(st);
  }
  EXPECT_THROW(Recorder({dir, MeasureSet{}, {}, true}), std::runtime_error);
  // A state that does not describe these files.
  auto st = *load_state(state_path(dir));
  const auto good = st;
  st.last_row_step = 100;
  save_state(state_path(dir), st);
  EXPECT_THROW(Recorder(options(dir, true)), std::runtime_error);
  save_state(state_path(dir), good);
  EXPECT_NO_THROW(Recorder(options(dir, true)));
  fs::resize_file(dir + "/poses.csv", 10);
  EXPECT_THROW(Recorder(options(dir, true)), std::runtime_error);
}

TEST(CsvField, QuotesWhenNeeded) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
}

}  // namespace
}  // namespace swarm::monitor
