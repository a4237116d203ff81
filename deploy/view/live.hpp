// swarm view's DDS edge: joins a running run as one more read-only participant
// (the view's pose stream, the monitor's measures, run info and events) and
// keeps the latest of each for the web page.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace swarm::view {

class LiveRun {
 public:
  /// Starts reading run `run_dir` (dds/domain and dds/watch.xml) on a thread of its own.
  explicit LiveRun(std::string run_dir);
  ~LiveRun();
  LiveRun(const LiveRun&) = delete;
  LiveRun& operator=(const LiveRun&) = delete;

  /// The latest poses, the measures rows from `measures_from` on and the events
  /// from `events_from` on, as JSON.
  nlohmann::json state(std::size_t measures_from, std::size_t events_from) const;

 private:
  void loop();

  std::string run_dir_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mu_;
  std::int64_t step_ = -1;
  nlohmann::json robots_ = nlohmann::json::array();
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> measures_;
  nlohmann::json events_ = nlohmann::json::array();
  std::string status_ = "waiting";
  std::string error_;
  std::int64_t steps_ = 0;
  std::thread thread_;
};

}  // namespace swarm::view
