// swarm_view [RUN_DIR ...] [--port P] [--host H]: a local web page that shows
// runs as they go (live, over DDS) and after they end (replay, from run.sqlite).
// `swarm view` hands its command line to this program.
#include <httplib.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "common/cli.hpp"
#include "common/run_folder.hpp"
#include "common/exit_codes.hpp"
#include "view/host_check.hpp"
#include "view/shown_paths.hpp"
#include "view/live.hpp"
#include "view/replay.hpp"

namespace {

namespace fs = std::filesystem;
namespace run_folder = swarm::run_folder;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::string exe_dir() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

/// The newest folder of ./runs that holds a scenario (what `swarm run` made last).
std::string newest_run() {
  std::error_code ec;
  fs::path best;
  fs::file_time_type best_t{};
  for (const auto& e : fs::directory_iterator("runs", ec)) {
    if (!e.is_directory() || !fs::exists(run_folder::path(e.path(), run_folder::File::kScenario))) continue;
    const auto t = fs::last_write_time(run_folder::path(e.path(), run_folder::File::kScenario), ec);
    if (best.empty() || t > best_t) {
      best = e.path();
      best_t = t;
    }
  }
  return best.string();
}

struct Run {
  std::string dir;
  nlohmann::json scenario;
  std::mutex mu;
  std::unique_ptr<swarm::view::LiveRun> live;  // joined on the first live request
};

/// Text of the record as the API gives it: no absolute path of this machine (shown_paths.hpp).
std::string shown_text(const Run& r, const std::string& text) {
  return swarm::view::without_paths(text, swarm::view::dir_spellings(r.dir), swarm::view::shown_dir(r.dir));
}

/// Every event's detail without absolute paths (a failed run's "see RUN/logs/world.log").
void strip_paths(const Run& r, nlohmann::json& events) {
  if (!events.is_array()) return;
  const auto spellings = swarm::view::dir_spellings(r.dir);
  const auto name = swarm::view::shown_dir(r.dir);
  for (auto& e : events) {
    if (e.contains("detail") && e["detail"].is_string()) e["detail"] = swarm::view::without_paths(e["detail"].get<std::string>(), spellings, name);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm view: watch runs in a browser, live or replayed", "swarm view"};
  swarm::cli::add_version(app, "swarm_view");
  std::vector<std::string> dirs;
  std::string host = "127.0.0.1";
  int port = 0;
  app.add_option("run_dir", dirs, "run folders (default: the newest folder of ./runs)");
  app.add_option("--port", port, "TCP port (default: a free one)")->check(CLI::Range(0, 65535));
  app.add_option("--host", host, "address to listen on (default 127.0.0.1: this machine only)");
  if (const auto rc = swarm::cli::parse(app, argc, argv, "swarm view")) return *rc;
  if (dirs.empty()) {
    const auto d = newest_run();
    if (d.empty()) {
      std::cerr << "swarm view: no run folder given and none in ./runs\n";
      return swarm::exit_code::kBadInput;
    }
    dirs.push_back(d);
  }
  std::vector<std::unique_ptr<Run>> runs;
  for (const auto& d : dirs) {
    if (!fs::is_directory(d) || !fs::exists(run_folder::path(d, run_folder::File::kScenario))) {
      std::cerr << "swarm view: " << d << ": not a run folder (no scenario.yaml)\n";
      return swarm::exit_code::kBadInput;
    }
    auto r = std::make_unique<Run>();
    r->dir = d;
    try {
      r->scenario = swarm::view::scenario_json(d);
    } catch (const std::exception& e) {
      std::cerr << "swarm view: " << e.what() << "\n";
      return swarm::exit_code::kBadInput;
    }
    runs.push_back(std::move(r));
  }
  const fs::path page = fs::path(exe_dir()) / "swarm_view_page";
  if (!fs::exists(page / "index.html")) {
    std::cerr << "swarm view: " << page.string() << "/index.html: missing (is the build complete?)\n";
    return 1;
  }

  httplib::Server server;
  server.set_mount_point("/", page.string());
  // Only requests for this view's own address and port (DNS rebinding: host_check.hpp).
  std::atomic<int> bound_port{0};
  server.set_pre_routing_handler([&](const httplib::Request& req, httplib::Response& res) {
    if (swarm::view::host_allowed(req.get_header_value("Host"), bound_port)) return httplib::Server::HandlerResponse::Unhandled;
    res.status = 403;
    res.set_content("swarm view: Host '" + req.get_header_value("Host") + "' is not this view's address\n", "text/plain");
    return httplib::Server::HandlerResponse::Handled;
  });
  auto run_of = [&](const httplib::Request& req, httplib::Response& res) -> Run* {
    const auto k = std::stoul(req.matches[1]);
    if (k >= runs.size()) {
      res.status = 404;
      return nullptr;
    }
    return runs[k].get();
  };
  auto send = [](httplib::Response& res, const nlohmann::json& j) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "application/json");
  };
  server.Get("/api/runs", [&](const httplib::Request&, httplib::Response& res) {
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const auto& r = *runs[k];
      list.push_back({{"index", k},
                      {"dir", swarm::view::shown_dir(r.dir)},
                      {"name", fs::path(swarm::view::shown_dir(r.dir)).filename().string()},
                      {"finished", swarm::view::finished(r.dir)},
                      {"scenario", r.scenario}});
    }
    send(res, list);
  });
  server.Get(R"(/api/run/(\d+)/replay)", [&](const httplib::Request& req, httplib::Response& res) {
    Run* r = run_of(req, res);
    if (!r) return;
    try {
      auto j = swarm::view::replay_json(r->dir);
      strip_paths(*r, j["events"]);
      send(res, j);
    } catch (const std::exception& e) {
      res.status = 404;
      send(res, {{"error", shown_text(*r, e.what())}});
    }
  });
  server.Get(R"(/api/run/(\d+)/live)", [&](const httplib::Request& req, httplib::Response& res) {
    Run* r = run_of(req, res);
    if (!r) return;
    auto arg = [&](const char* k) -> std::size_t {
      return req.has_param(k) ? static_cast<std::size_t>(std::stoull(req.get_param_value(k))) : 0;
    };
    std::lock_guard<std::mutex> lock(r->mu);
    if (!r->live) r->live = std::make_unique<swarm::view::LiveRun>(r->dir);
    auto j = r->live->state(arg("m"), arg("e"));
    strip_paths(*r, j["events"]);
    j["finished"] = swarm::view::finished(r->dir);
    send(res, j);
  });

  const int bound = port > 0 ? (server.bind_to_port(host, port) ? port : -1) : server.bind_to_any_port(host);
  if (bound <= 0) {
    std::cerr << "swarm view: cannot listen on " << host << ":" << port << "\n";
    return swarm::exit_code::kBadInput;
  }
  bound_port = bound;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // Ctrl-C: the handler only raises a flag; this thread stops the server.
  std::atomic<bool> done{false};
  std::thread stopper([&] {
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    // Again until the server has stopped: a stop before it runs would be lost.
    while (!done) {
      server.stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  std::printf("swarm view: http://%s:%d/ (%zu run%s; Ctrl-C stops)\n", host.c_str(), bound, runs.size(),
              runs.size() == 1 ? "" : "s");
  std::fflush(stdout);
  server.listen_after_bind();
  done = true;
  g_stop = true;
  stopper.join();
  runs.clear();  // leaves every live run's domain
  return 0;
}
