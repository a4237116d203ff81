#include "monitor/core/recorder.hpp"

#include <stdexcept>

namespace swarm::monitor {
namespace {

std::FILE* open_csv(const std::string& path, const std::string& header) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  std::fputs(header.c_str(), f);
  std::fputc('\n', f);
  std::fflush(f);
  return f;
}

}  // namespace

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

Recorder::Recorder(const std::string& dir) {
  std::string header;
  for (const auto& c : metrics_columns()) header += (header.empty() ? "" : ",") + c;
  metrics_ = open_csv(dir + "/metrics.csv", header);
  poses_ = open_csv(dir + "/poses.csv", "step,robot,x,y,theta,state,red,group,insider,outsider,degree,alive");
  events_ = open_csv(dir + "/events.csv", "step,kind,robot,detail");
}

Recorder::~Recorder() {
  for (std::FILE* f : {metrics_, poses_, events_}) {
    if (f) std::fclose(f);
  }
}

void Recorder::metrics(const MetricsRow& r) {
  std::string line;
  for (const auto& v : metrics_values(r)) line += (line.empty() ? "" : ",") + v;
  std::fprintf(metrics_, "%s\n", line.c_str());
  std::fflush(metrics_);
}

void Recorder::poses(std::int64_t step, const std::vector<RobotSample>& robots) {
  for (const auto& r : robots) {
    std::fprintf(poses_, "%lld,%d,%.6f,%.6f,%.6f,%d,%d,%d,%d,%d,%d,%d\n", static_cast<long long>(step), r.robot,
                 r.position.x(), r.position.y(), r.theta, r.state, r.red ? 1 : 0, r.group, r.insider ? 1 : 0,
                 r.outsider ? 1 : 0, r.degree, r.alive ? 1 : 0);
  }
  std::fflush(poses_);
}

void Recorder::event(const EventRow& e) {
  std::fprintf(events_, "%lld,%s,%d,%s\n", static_cast<long long>(e.step), csv_field(e.kind).c_str(), e.robot,
               csv_field(e.detail).c_str());
  std::fflush(events_);
}

}  // namespace swarm::monitor
