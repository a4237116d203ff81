#include "monitor/core/database.hpp"

#include <cmath>
#include <stdexcept>

namespace swarm::monitor {
namespace {

std::string quoted(const std::string& name) { return "\"" + name + "\""; }

constexpr const char* kPoseColumns[] = {"step",     "robot",    "x",      "y",     "theta", "state", "red",
                                        "group",    "insider",  "outsider", "degree", "alive", "beta",
                                        "delivered_component"};

}  // namespace

RunDatabase::RunDatabase(const std::string& path, const std::vector<Column>& columns)
    : path_(path), columns_(columns) {
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  db_.reset(raw);  // owned even when the open failed
  if (rc != SQLITE_OK) fail("cannot open");
  sqlite3_busy_timeout(db_.get(), 10000);
  // WAL: readers (a report, a test) never block the monitor; NORMAL: a killed
  // process loses no committed transaction (only a power cut could).
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=NORMAL");
  exec("CREATE TABLE IF NOT EXISTS scenario (key TEXT PRIMARY KEY, value TEXT)");
  std::string samples = "CREATE TABLE IF NOT EXISTS samples (";
  for (std::size_t i = 0; i < columns.size(); ++i) {
    samples += (i ? ", " : "") + quoted(columns[i].name) + (columns[i].integer ? " INTEGER" : " REAL");
    if (i == 0) samples += " PRIMARY KEY";
  }
  exec(samples + ")");
  exec(
      "CREATE TABLE IF NOT EXISTS poses (step INTEGER NOT NULL, robot INTEGER NOT NULL, x REAL, y REAL, "
      "theta REAL, state INTEGER, red INTEGER, \"group\" INTEGER, insider INTEGER, outsider INTEGER, "
      "degree INTEGER, alive INTEGER, beta REAL, delivered_component INTEGER, PRIMARY KEY (step, robot)) WITHOUT ROWID");
  exec("CREATE TABLE IF NOT EXISTS events (seq INTEGER PRIMARY KEY, step INTEGER, kind TEXT, robot INTEGER, detail TEXT)");

  // A database left by a run with other columns is not this run's.
  {
    Stmt info = prepare("PRAGMA table_info(samples)");
    std::vector<std::string> have;
    while (sqlite3_step(info.get()) == SQLITE_ROW) {
      have.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(info.get(), 1)));
    }
    bool same = have.size() == columns.size();
    for (std::size_t i = 0; same && i < have.size(); ++i) same = have[i] == columns[i].name;
    if (!same) fail("its samples table has other columns than this run's metrics.csv");
  }

  std::string marks = "?";
  for (std::size_t i = 1; i < columns.size(); ++i) marks += ",?";
  insert_sample_ = prepare("INSERT OR REPLACE INTO samples VALUES (" + marks + ")");
  std::string pose_cols, pose_marks;
  for (const char* c : kPoseColumns) {
    if (!pose_cols.empty()) {
      pose_cols += ',';
      pose_marks += ',';
    }
    pose_cols += quoted(c);
    pose_marks += '?';
  }
  insert_pose_ = prepare("INSERT OR REPLACE INTO poses (" + pose_cols + ") VALUES (" + pose_marks + ")");
  insert_event_ = prepare("INSERT OR REPLACE INTO events (seq, step, kind, robot, detail) VALUES (?,?,?,?,?)");
  put_scenario_ = prepare("INSERT OR REPLACE INTO scenario (key, value) VALUES (?,?)");
}

RunDatabase::~RunDatabase() {
  if (in_transaction_) {
    // An unfinished snapshot is not part of the record.
    sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

void RunDatabase::fail(const std::string& what) const {
  throw std::runtime_error(path_ + ": " + what + (db_ ? std::string(": ") + sqlite3_errmsg(db_.get()) : ""));
}

void RunDatabase::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw std::runtime_error(path_ + ": " + sql.substr(0, 40) + ": " + msg);
  }
}

RunDatabase::Stmt RunDatabase::prepare(const std::string& sql) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db_.get(), sql.c_str(), -1, &s, nullptr) != SQLITE_OK) fail("cannot prepare " + sql.substr(0, 40));
  return Stmt(s);
}

void RunDatabase::step(sqlite3_stmt* s, const char* what) {
  const int rc = sqlite3_step(s);
  sqlite3_reset(s);
  sqlite3_clear_bindings(s);
  if (rc != SQLITE_DONE) fail(what);
}

void RunDatabase::put_scenario(const std::vector<std::pair<std::string, std::string>>& rows) {
  begin();
  for (const auto& [k, v] : rows) {
    sqlite3_bind_text(put_scenario_.get(), 1, k.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(put_scenario_.get(), 2, v.c_str(), -1, SQLITE_TRANSIENT);
    step(put_scenario_.get(), "scenario row");
  }
  commit();
}

void RunDatabase::truncate_after(std::int64_t last_row_step, std::int64_t last_pose_step, std::int64_t events) {
  begin();
  for (const auto& [sql, bound] : {std::pair{"DELETE FROM samples WHERE step > ?", last_row_step},
                                   std::pair{"DELETE FROM poses WHERE step > ?", last_pose_step},
                                   std::pair{"DELETE FROM events WHERE seq >= ?", events}}) {
    Stmt s = prepare(sql);
    sqlite3_bind_int64(s.get(), 1, bound);
    step(s.get(), sql);
  }
  commit();
}

void RunDatabase::begin() {
  if (in_transaction_) return;
  exec("BEGIN");
  in_transaction_ = true;
}

void RunDatabase::commit() {
  if (!in_transaction_) return;
  exec("COMMIT");
  in_transaction_ = false;
}

void RunDatabase::sample(const std::vector<double>& values) {
  if (values.size() != columns_.size()) fail("a sample with " + std::to_string(values.size()) + " values");
  begin();
  sqlite3_stmt* s = insert_sample_.get();
  for (std::size_t i = 0; i < values.size(); ++i) {
    const int k = static_cast<int>(i) + 1;
    if (std::isnan(values[i])) sqlite3_bind_null(s, k);
    else if (columns_[i].integer) sqlite3_bind_int64(s, k, std::llround(values[i]));
    else sqlite3_bind_double(s, k, values[i]);
  }
  step(s, "sample row");
}

void RunDatabase::poses(std::int64_t step_no, const std::vector<RobotSample>& robots,
                        const std::vector<int>& delivered) {
  begin();
  sqlite3_stmt* s = insert_pose_.get();
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const auto& r = robots[i];
    sqlite3_bind_int64(s, 1, step_no);
    sqlite3_bind_int(s, 2, r.robot);
    sqlite3_bind_double(s, 3, r.position.x());
    sqlite3_bind_double(s, 4, r.position.y());
    sqlite3_bind_double(s, 5, r.theta);
    sqlite3_bind_int(s, 6, r.state);
    sqlite3_bind_int(s, 7, r.red ? 1 : 0);
    sqlite3_bind_int(s, 8, r.group);
    sqlite3_bind_int(s, 9, r.insider ? 1 : 0);
    sqlite3_bind_int(s, 10, r.outsider ? 1 : 0);
    sqlite3_bind_int(s, 11, r.degree);
    sqlite3_bind_int(s, 12, r.alive ? 1 : 0);
    sqlite3_bind_double(s, 13, r.beta);
    sqlite3_bind_int(s, 14, i < delivered.size() ? delivered[i] : -1);
    step(s, "pose row");
  }
}

void RunDatabase::event(std::int64_t seq, const EventRow& e) {
  begin();
  sqlite3_stmt* s = insert_event_.get();
  sqlite3_bind_int64(s, 1, seq);
  sqlite3_bind_int64(s, 2, e.step);
  sqlite3_bind_text(s, 3, e.kind.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(s, 4, e.robot);
  sqlite3_bind_text(s, 5, e.detail.c_str(), -1, SQLITE_TRANSIENT);
  step(s, "event row");
}

}  // namespace swarm::monitor
