#include "view/replay.hpp"
#include "common/run_folder.hpp"

#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "scenario/scenario.hpp"

namespace swarm::view {
namespace {

namespace fs = std::filesystem;

struct DbClose {
  void operator()(sqlite3* d) const { sqlite3_close(d); }
};
struct StmtFinalize {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Db = std::unique_ptr<sqlite3, DbClose>;
using Stmt = std::unique_ptr<sqlite3_stmt, StmtFinalize>;

Stmt prepare(sqlite3* db, const std::string& path, const char* sql) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK) {
    throw std::runtime_error(path + ": " + sqlite3_errmsg(db));
  }
  return Stmt(s);
}

nlohmann::json column_value(sqlite3_stmt* s, int i) {
  switch (sqlite3_column_type(s, i)) {
    case SQLITE_INTEGER: return sqlite3_column_int64(s, i);
    case SQLITE_FLOAT: return sqlite3_column_double(s, i);
    case SQLITE_TEXT: return std::string(reinterpret_cast<const char*>(sqlite3_column_text(s, i)));
    default: return nullptr;
  }
}

}  // namespace

nlohmann::json scenario_json(const std::string& run_dir) {
  const auto s = scenario::load(run_folder::path(run_dir, run_folder::File::kScenario).string(), {});
  nlohmann::json obstacles = nlohmann::json::array();
  for (const auto& o : s.obstacles) {
    if (o.kind == scenario::Obstacle::Kind::kDisc) {
      obstacles.push_back({{"disc", {o.centre.x(), o.centre.y(), o.radius}}});
    } else {
      nlohmann::json vs = nlohmann::json::array();
      for (const auto& v : o.vertices) vs.push_back({v.x(), v.y()});
      obstacles.push_back({{"polygon", vs}});
    }
  }
  return {{"robots", s.robots},
          {"steps", s.steps},
          {"seed", s.seed},
          {"mode", scenario::to_string(s.mode)},
          {"algorithm", scenario::to_string(s.algorithm)},
          {"beta", s.beta},
          {"noise", s.noise.message_loss},
          {"comm_range", s.comm_range},
          {"body_radius", s.body_radius},
          {"step_ms", s.step_ms},
          {"time_scale", s.time_scale},
          {"sample_interval", s.sample_interval},
          {"pose_interval", s.pose_interval},
          {"view_pose_interval", s.view_pose_interval},
          {"beacon", {{"enabled", s.beacon.enabled}, {"x", s.beacon.x}, {"y", s.beacon.y}}},
          {"obstacles", obstacles}};
}

bool finished(const std::string& run_dir) {
  const auto j = run_folder::read_summary(run_dir);  // absent or half-written: not yet
  return j && run_folder::finished(*j);
}

nlohmann::json replay_json(const std::string& run_dir) {
  const std::string path = run_folder::path(run_dir, run_folder::File::kSqlite).string();
  if (!fs::exists(path)) throw std::runtime_error(path + ": no such file");
  sqlite3* raw = nullptr;
  if (sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    Db close(raw);
    throw std::runtime_error(path + ": cannot open");
  }
  Db db(raw);
  sqlite3_busy_timeout(db.get(), 5000);
  nlohmann::json out;
  {
    auto s = prepare(db.get(), path, "SELECT * FROM samples ORDER BY 1");
    nlohmann::json cols = nlohmann::json::array();
    const int n = sqlite3_column_count(s.get());
    for (int i = 0; i < n; ++i) cols.push_back(sqlite3_column_name(s.get(), i));
    nlohmann::json rows = nlohmann::json::array();
    while (sqlite3_step(s.get()) == SQLITE_ROW) {
      nlohmann::json row = nlohmann::json::array();
      for (int i = 0; i < n; ++i) row.push_back(column_value(s.get(), i));
      rows.push_back(std::move(row));
    }
    out["columns"] = std::move(cols);
    out["measures"] = std::move(rows);
  }
  {
    // delivered_component: absent from records made before it (then -1, "not known").
    bool delivered = false;
    {
      auto info = prepare(db.get(), path, "PRAGMA table_info(poses)");
      while (sqlite3_step(info.get()) == SQLITE_ROW) {
        const auto* name = reinterpret_cast<const char*>(sqlite3_column_text(info.get(), 1));
        if (name != nullptr && std::string(name) == "delivered_component") delivered = true;
      }
    }
    auto s = prepare(db.get(), path,
                     delivered ? "SELECT step, robot, x, y, theta, state, red, \"group\", degree, alive, beta, "
                                 "delivered_component FROM poses ORDER BY step, robot"
                               : "SELECT step, robot, x, y, theta, state, red, \"group\", degree, alive, beta, -1 "
                                 "FROM poses ORDER BY step, robot");
    nlohmann::json frames = nlohmann::json::array();
    std::int64_t cur = -1;
    nlohmann::json robots = nlohmann::json::array();
    while (sqlite3_step(s.get()) == SQLITE_ROW) {
      const std::int64_t step = sqlite3_column_int64(s.get(), 0);
      if (step != cur && cur >= 0) {
        frames.push_back({{"step", cur}, {"robots", std::move(robots)}});
        robots = nlohmann::json::array();
      }
      cur = step;
      nlohmann::json r = nlohmann::json::array();
      for (int i = 1; i <= 11; ++i) r.push_back(column_value(s.get(), i));
      robots.push_back(std::move(r));
    }
    if (cur >= 0) frames.push_back({{"step", cur}, {"robots", std::move(robots)}});
    out["frames"] = std::move(frames);
  }
  {
    auto s = prepare(db.get(), path, "SELECT step, kind, robot, detail FROM events ORDER BY seq");
    nlohmann::json ev = nlohmann::json::array();
    while (sqlite3_step(s.get()) == SQLITE_ROW) {
      ev.push_back({{"step", column_value(s.get(), 0)},
                    {"kind", column_value(s.get(), 1)},
                    {"robot", column_value(s.get(), 2)},
                    {"detail", column_value(s.get(), 3)}});
    }
    out["events"] = std::move(ev);
  }
  return out;
}

}  // namespace swarm::view
