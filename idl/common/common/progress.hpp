// How a long job tells its progress (swarm run, swarm sweep): a rate measured
// over the last few seconds, the time left from it, and the choice between a
// line rewritten in place (stderr is a terminal) and a plain line every few
// seconds (a log: CI, nohup, a pipe). Pure: the caller passes the wall time.
// Header-only; link swarm_common.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <optional>
#include <string>
#include <utility>

namespace swarm::progress {

/// "42 s", "12 min", "1.5 h"; "?" for a time not known (negative, NaN, inf).
inline std::string duration_text(double s) {
  char buf[64];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 90) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 5400) std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

/// Work done against wall time: the rate over the last `window_s` seconds of
/// readings (so a slow start-up or a busy minute fades out of it).
class RateMeter {
 public:
  explicit RateMeter(double window_s = 10.0) : window_s_(window_s) {}

  /// One reading: `done` units of work at wall time `t_s` (seconds, any origin, not decreasing).
  void add(double t_s, double done) {
    readings_.emplace_back(t_s, done);
    // Keep one reading older than the window, so the rate always spans it.
    while (readings_.size() > 2 && readings_[1].first <= t_s - window_s_) readings_.pop_front();
  }
  /// Units per second; nothing until the readings span at least 0.5 s.
  std::optional<double> per_s() const {
    if (readings_.size() < 2) return std::nullopt;
    const double dt = readings_.back().first - readings_.front().first;
    if (dt < 0.5) return std::nullopt;
    return (readings_.back().second - readings_.front().second) / dt;
  }
  /// Seconds until `total` at the current rate; nothing without a positive rate.
  std::optional<double> eta_s(double total) const {
    const auto r = per_s();
    if (!r || *r <= 0 || readings_.empty()) return std::nullopt;
    return std::max(0.0, total - readings_.back().second) / *r;
  }

 private:
  double window_s_;
  std::deque<std::pair<double, double>> readings_;
};

/// When a plain progress line is due: at the first call, then every `interval_s`.
class Every {
 public:
  explicit Every(double interval_s) : interval_s_(interval_s) {}
  bool due(double t_s) {
    if (last_ && t_s - *last_ < interval_s_) return false;
    last_ = t_s;
    return true;
  }

 private:
  double interval_s_;
  std::optional<double> last_;
};

}  // namespace swarm::progress
