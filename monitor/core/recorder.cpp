#include "monitor/core/recorder.hpp"
#include "common/run_folder.hpp"

#include <filesystem>
#include <stdexcept>

#include "common/csv.hpp"

namespace swarm::monitor {
namespace {

namespace fs = std::filesystem;

std::FILE* open_file(const std::string& path, const char* mode) {
  std::FILE* f = std::fopen(path.c_str(), mode);
  if (!f) throw std::runtime_error("cannot write " + path);
  return f;
}

/// Cuts `path` back to `bytes`: what lies beyond was written for a snapshot
/// whose record was never committed.
void cut_back(const std::string& path, std::uint64_t bytes) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) throw std::runtime_error("cannot resume: " + path + " is missing");
  if (size < bytes) {
    throw std::runtime_error("cannot resume: " + path + " has " + std::to_string(size) +
                             " bytes, fewer than the " + std::to_string(bytes) + " the monitor's state records");
  }
  if (size > bytes) fs::resize_file(path, bytes);
}

/// The first field of the last line of `path` (a file that ends with a newline).
std::string last_row_key(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return "";
  std::string tail;
  if (std::fseek(f, 0, SEEK_END) == 0) {
    const long size = std::ftell(f);
    const long from = size > 4096 ? size - 4096 : 0;
    std::fseek(f, from, SEEK_SET);
    tail.resize(static_cast<std::size_t>(size - from));
    tail.resize(std::fread(tail.data(), 1, tail.size(), f));
  }
  std::fclose(f);
  if (!tail.empty() && tail.back() == '\n') tail.pop_back();
  const auto start = tail.rfind('\n');
  const std::string line = start == std::string::npos ? tail : tail.substr(start + 1);
  return line.substr(0, line.find(','));
}

/// The files, cut back, must end where the state says: with the last row's step.
void check_last_row(const std::string& path, std::int64_t last_row_step) {
  if (last_row_step < 0) return;
  const std::string key = last_row_key(path);
  if (key != std::to_string(last_row_step)) {
    throw std::runtime_error("cannot resume: " + path + " ends with step '" + key + "', the monitor's state with step " +
                             std::to_string(last_row_step));
  }
}

}  // namespace

const std::string& poses_header() {
  static const std::string h = "step,robot,x,y,theta,state,red,group,insider,outsider,degree,alive,beta,delivered_component";
  return h;
}

std::string csv_field(const std::string& s) { return csv::field(s); }

Recorder::Recorder(const Options& o) : dir_(o.dir), measures_(o.measures), columns_(metrics_columns(o.measures)) {
  for (const auto& c : columns_) header_ += (header_.empty() ? "" : ",") + c.name;
  namespace rf = run_folder;
  const std::string metrics = rf::path(dir_, rf::File::kMetrics).string(),
                    poses = rf::path(dir_, rf::File::kPoses).string(),
                    events = rf::path(dir_, rf::File::kEvents).string();
  const std::string db = run_folder::path(dir_, run_folder::File::kSqlite).string();
  if (o.resume) restored_ = load_state(state_path(dir_));
  if (restored_) {
    const auto& st = *restored_;
    if (st.columns != header_) {
      throw std::runtime_error("cannot resume: " + metrics + " was recorded with the columns '" + st.columns +
                               "', this scenario gives '" + header_ + "'");
    }
    cut_back(metrics, st.marks.metrics_bytes);
    cut_back(poses, st.marks.poses_bytes);
    cut_back(events, st.marks.events_bytes);
    check_last_row(metrics, st.last_row_step);
    if (st.samples > 0 && fs::file_size(poses) > poses_header().size() + 1) check_last_row(poses, st.last_pose_step);
    metrics_ = {open_file(metrics, "a"), st.marks.metrics_bytes};
    poses_ = {open_file(poses, "a"), st.marks.poses_bytes};
    events_ = {open_file(events, "a"), st.marks.events_bytes};
    event_count_ = st.marks.events;
    db_ = std::make_unique<RunDatabase>(db, columns_);
    db_->truncate_after(st.last_row_step, st.last_pose_step, st.marks.events);
  } else {
    std::error_code ec;
    fs::remove(state_path(dir_), ec);
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db + suffix, ec);
    metrics_.f = open_file(metrics, "w");
    poses_.f = open_file(poses, "w");
    events_.f = open_file(events, "w");
    write(metrics_, header_ + "\n");
    write(poses_, poses_header() + "\n");
    write(events_, "step,kind,robot,detail\n");
    for (File* f : {&metrics_, &poses_, &events_}) std::fflush(f->f);
    db_ = std::make_unique<RunDatabase>(db, columns_);
  }
  db_->put_scenario(o.scenario_rows);
}

Recorder::~Recorder() {
  for (File* f : {&metrics_, &poses_, &events_}) {
    if (f->f) std::fclose(f->f);
  }
}

void Recorder::write(File& file, const std::string& line) {
  if (std::fputs(line.c_str(), file.f) < 0) throw std::runtime_error("cannot write to the run folder " + dir_);
  file.bytes += line.size();
}

void Recorder::event(const EventRow& e) {
  write(events_, std::to_string(e.step) + "," + csv_field(e.kind) + "," + std::to_string(e.robot) + "," +
                     csv_field(e.detail) + "\n");
  db_->event(event_count_++, e);
}

void Recorder::sample(const MetricsRow& r) {
  std::string line;
  for (const auto& v : metrics_values(r, measures_)) line += (line.empty() ? "" : ",") + v;
  write(metrics_, line + "\n");
  db_->sample(metrics_numbers(r, measures_));
}

void Recorder::poses(std::int64_t step, const std::vector<RobotSample>& robots) {
  const auto delivered = delivered_components(robots);
  std::string rows;
  char buf[256];
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const auto& p = robots[i];
    std::snprintf(buf, sizeof buf, "%lld,%d,%.6f,%.6f,%.6f,%d,%d,%d,%d,%d,%d,%d,%.6g,%d\n", static_cast<long long>(step),
                  p.robot, p.position.x(), p.position.y(), p.theta, p.state, p.red ? 1 : 0, p.group, p.insider ? 1 : 0,
                  p.outsider ? 1 : 0, p.degree, p.alive ? 1 : 0, p.beta, delivered[i]);
    rows += buf;
  }
  write(poses_, rows);
  db_->poses(step, robots, delivered);
}

void Recorder::commit(MonitorState& state) {
  // Database first, CSV files next, the state last: whatever a crash leaves
  // beyond the state's marks is cut away (files) or replaced (database) on resume.
  db_->commit();
  for (File* f : {&metrics_, &poses_, &events_}) {
    if (std::fflush(f->f) != 0) throw std::runtime_error("cannot write to the run folder " + dir_);
  }
  state.columns = header_;
  state.marks = {metrics_.bytes, poses_.bytes, events_.bytes, event_count_};
  save_state(state_path(dir_), state);
}

}  // namespace swarm::monitor
