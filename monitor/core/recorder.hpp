// Writes a run folder (DESIGN.md section 1): metrics.csv, poses.csv,
// events.csv. Every row is flushed as it is written, so that a crash loses
// nothing already recorded.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "monitor/core/metrics.hpp"

namespace swarm::monitor {

struct EventRow {
  std::int64_t step = 0;
  std::string kind;
  int robot = -1;
  std::string detail;
};

class Recorder {
 public:
  /// Opens (truncating) the three CSV files in `dir`. Throws std::runtime_error.
  explicit Recorder(const std::string& dir);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void metrics(const MetricsRow& r);
  void poses(std::int64_t step, const std::vector<RobotSample>& robots);
  void event(const EventRow& e);

 private:
  std::FILE* metrics_ = nullptr;
  std::FILE* poses_ = nullptr;
  std::FILE* events_ = nullptr;
};

/// Quotes a CSV field when it needs it.
std::string csv_field(const std::string& s);

}  // namespace swarm::monitor
