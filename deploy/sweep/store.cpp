#include "sweep/store.hpp"

#include <sqlite3.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/assert.hpp"
#include "common/csv.hpp"
#include "scenario/keys.hpp"
#include "scenario/yaml_text.hpp"

namespace swarm::sweep {
namespace {

std::string sql_name(const std::string& name) {
  std::string out = "\"";
  for (char ch : name) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

bool is_integer(const std::string& t) {
  long long v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool is_number(const std::string& t) {
  if (t.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(v);
}

using csv::split_row;

/// Binds a value of a declared type.
void bind_value(sqlite3_stmt* st, int i, const std::string& type, const std::optional<std::string>& v) {
  if (!v || v->empty()) {
    sqlite3_bind_null(st, i);
  } else if (type == "INTEGER" && is_integer(*v)) {
    sqlite3_bind_int64(st, i, std::stoll(*v));
  } else if ((type == "REAL" || type == "INTEGER") && is_number(*v)) {
    sqlite3_bind_double(st, i, std::strtod(v->c_str(), nullptr));
  } else if (*v == "true" || *v == "false") {
    if (type == "TEXT") sqlite3_bind_text(st, i, v->c_str(), -1, SQLITE_TRANSIENT);
    else sqlite3_bind_int(st, i, *v == "true" ? 1 : 0);
  } else {
    sqlite3_bind_text(st, i, v->c_str(), -1, SQLITE_TRANSIENT);
  }
}

}  // namespace

const std::vector<std::pair<std::string, std::string>>& main_keys() {
  static const auto keys = [] {
    std::vector<std::pair<std::string, std::string>> out;
    for (std::string_view name : {"algorithm", "robots", "steps", "seed", "mode", "alpha", "beta", "cadence",
                                  "comm_range", "sample_interval", "noise.level", "noise.message_loss",
                                  "noise.actuator", "noise.light", "noise.ir", "speed_ratio"}) {
      const scenario::KeySpec* k = scenario::find_key(name);
      SWARM_ASSERT(k != nullptr);
      // The column's type is the key's (keys.hpp): integers INTEGER, numbers REAL, choices TEXT.
      const char* type = k->type == scenario::KeyType::kInt    ? "INTEGER"
                         : k->type == scenario::KeyType::kReal ? "REAL"
                                                               : "TEXT";
      out.emplace_back(std::string(name), type);
    }
    return out;
  }();
  return keys;
}

std::map<std::string, std::string> main_values(const std::string& scenario_yaml) {
  std::map<std::string, std::string> out;
  const YAML::Node root = YAML::Load(scenario_yaml);
  for (const auto& [key, type] : main_keys()) {
    YAML::Node n = YAML::Clone(root);
    std::stringstream parts(key);
    std::string part;
    bool found = true;
    while (std::getline(parts, part, '.')) {
      if (!n.IsMap() || !n[part]) {
        found = false;
        break;
      }
      n = n[part];
    }
    if (found) out[key] = scenario::describe(n);
  }
  return out;
}

std::string column_name(const std::string& key) {
  std::string out;
  for (char ch : key) out += (ch == '.' || ch == '-' || ch == ' ') ? '_' : ch;
  return out;
}

std::string value_type(const std::vector<std::string>& values) {
  bool all_int = !values.empty(), all_num = !values.empty();
  for (const auto& v : values) {
    all_int = all_int && is_integer(v);
    all_num = all_num && is_number(v);
  }
  return all_int ? "INTEGER" : all_num ? "REAL" : "TEXT";
}

Store::Store(const std::string& path, const Sweep& s) {
  std::error_code ec;
  for (const char* suffix : {"", "-journal", "-wal", "-shm"}) std::filesystem::remove(path + suffix, ec);
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("cannot open " + path + ": " + why);
  }
  exec("PRAGMA journal_mode=DELETE");
  exec("PRAGMA synchronous=NORMAL");
  std::string sql = "CREATE TABLE runs (run_id INTEGER PRIMARY KEY, cell TEXT NOT NULL, cell_index INTEGER NOT NULL";
  auto& cols = columns_["runs"];
  cols = {{"run_id", "INTEGER"}, {"cell", "TEXT"}, {"cell_index", "INTEGER"}};
  for (const auto& a : s.axes) {
    for (std::size_t k = 0; k < a.keys.size(); ++k) {
      std::vector<std::string> vals;
      for (const auto& v : a.values) vals.push_back(v[k]);
      const std::string c = column_name(a.keys[k]);
      if (cols.count(c)) continue;
      cols[c] = value_type(vals);
      sql += ", " + sql_name(c) + " " + cols[c];
    }
  }
  for (const auto& [key, type] : main_keys()) {
    const std::string c = column_name(key);
    if (cols.count(c)) continue;
    cols[c] = type;
    sql += ", " + sql_name(c) + " " + type;
  }
  for (const auto& [c, type] : std::vector<std::pair<std::string, std::string>>{
           {"status", "TEXT"}, {"successful", "INTEGER"}, {"coherent", "INTEGER"}, {"disconnected_at", "INTEGER"},
           {"wall_s", "REAL"}, {"run_dir", "TEXT"}}) {
    if (cols.count(c)) continue;
    cols[c] = type;
    sql += ", " + sql_name(c) + " " + type;
  }
  exec(sql + ")");
  exec("CREATE TABLE samples (run_id INTEGER NOT NULL REFERENCES runs(run_id), step INTEGER NOT NULL)");
  exec("CREATE INDEX samples_run ON samples(run_id, step)");
  columns_["samples"] = {{"run_id", "INTEGER"}, {"step", "INTEGER"}};
}

Store::~Store() {
  if (db_) sqlite3_close(db_);
}

void Store::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err ? err : "unknown error";
    sqlite3_free(err);
    throw std::runtime_error("sweep.sqlite: " + why);
  }
}

void Store::ensure_column(const std::string& table, const std::string& column, const std::string& type) {
  auto& cols = columns_[table];
  if (cols.count(column)) return;
  exec("ALTER TABLE " + table + " ADD COLUMN " + sql_name(column) + " " + type);
  cols[column] = type;
}

void Store::add(int run_id, const Cell& c, const RunResult& r, const std::map<std::string, std::string>& scenario,
                const std::string& metrics_csv) {
  exec("BEGIN");
  try {
    std::vector<std::pair<std::string, std::optional<std::string>>> row = {
        {"run_id", std::to_string(run_id)}, {"cell", c.name}, {"cell_index", std::to_string(c.index)}};
    std::set<std::string> seen = {"run_id", "cell", "cell_index"};
    for (const auto& [k, v] : c.params) {
      if (seen.insert(column_name(k)).second) row.emplace_back(column_name(k), v);
    }
    for (const auto& [k, v] : scenario) {
      if (k == "seed") continue;
      if (seen.insert(column_name(k)).second) row.emplace_back(column_name(k), v);
    }
    seen.insert("seed");
    row.emplace_back("seed", std::to_string(r.seed));
    row.emplace_back("status", r.status);
    row.emplace_back("successful", r.successful ? "1" : "0");
    row.emplace_back("coherent", r.coherent ? "1" : "0");
    row.emplace_back("disconnected_at",
                     r.disconnected_at ? std::optional<std::string>(std::to_string(*r.disconnected_at)) : std::nullopt);
    row.emplace_back("wall_s", r.status == "completed" ? std::optional<std::string>(number(r.wall_s)) : std::nullopt);
    row.emplace_back("run_dir", r.run_dir);
    if (r.status == "completed") {
      for (const auto& [k, v] : r.means) {
        const std::string col = column_name(k);
        if (columns_["runs"].count(col) && seen.count(col)) continue;
        ensure_column("runs", col, "REAL");
        row.emplace_back(col, number(v));
      }
    }
    std::string sql = "INSERT INTO runs (", marks;
    for (std::size_t i = 0; i < row.size(); ++i) {
      sql += (i ? ", " : "") + sql_name(row[i].first);
      marks += i ? ", ?" : "?";
    }
    sql += ") VALUES (" + marks + ")";
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
      throw std::runtime_error(std::string("sweep.sqlite: ") + sqlite3_errmsg(db_));
    }
    for (std::size_t i = 0; i < row.size(); ++i) bind_value(st, static_cast<int>(i + 1), columns_["runs"][row[i].first], row[i].second);
    const int rc = sqlite3_step(st);
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE) throw std::runtime_error(std::string("sweep.sqlite: ") + sqlite3_errmsg(db_));

    if (!metrics_csv.empty()) {
      std::istringstream in(metrics_csv);
      std::string line;
      std::getline(in, line);
      const auto header = split_row(line);
      std::string ins = "INSERT INTO samples (run_id", qs = "?";
      for (const auto& h : header) {
        const std::string col = column_name(h);
        ensure_column("samples", col, col == "step" ? "INTEGER" : "REAL");
        ins += ", " + sql_name(col);
        qs += ", ?";
      }
      ins += ") VALUES (" + qs + ")";
      if (sqlite3_prepare_v2(db_, ins.c_str(), -1, &st, nullptr) != SQLITE_OK) {
        throw std::runtime_error(std::string("sweep.sqlite: ") + sqlite3_errmsg(db_));
      }
      while (std::getline(in, line)) {
        if (line.empty() || line == "\r") continue;
        const auto f = split_row(line);
        sqlite3_reset(st);
        sqlite3_bind_int64(st, 1, run_id);
        for (std::size_t i = 0; i < header.size(); ++i) {
          const std::string col = column_name(header[i]);
          bind_value(st, static_cast<int>(i + 2), columns_["samples"][col],
               i < f.size() ? std::optional<std::string>(f[i]) : std::nullopt);
        }
        if (sqlite3_step(st) != SQLITE_DONE) {
          const std::string why = sqlite3_errmsg(db_);
          sqlite3_finalize(st);
          throw std::runtime_error("sweep.sqlite: " + why);
        }
      }
      sqlite3_finalize(st);
    }
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

}  // namespace swarm::sweep
