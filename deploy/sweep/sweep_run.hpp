// The state of one `swarm sweep`, shared by the local sweep (runner.cpp) and
// its Slurm job array (slurm_run.cpp): the checks, the folder, the store, the
// runs to do and the pool that runs them. Internal to deploy/sweep.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "common/exit_codes.hpp"
#include "common/run_folder.hpp"
#include "common/progress.hpp"
#include "common/text_file.hpp"
#include "process/process.hpp"
#include "sweep/runner.hpp"
#include "sweep/store.hpp"
#include "sweep/sweep.hpp"

namespace swarm::sweep::detail {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// A file's text; "" when it cannot be read (a run that left no such file).
std::string read_text(const fs::path& p);
/// Written to a temporary file beside it, then renamed (common/text_file.hpp).
using text_file::write_atomic;
std::string default_dir();

using progress::duration_text;

struct Task {
  int run_id;  ///< 1-based position in the plan
  int cell;
  uint64_t seed;
  std::string rel;
  bool check = false;  ///< a multi-process cross-check run into DIR/check/<rel>
};

/// Where a cross-check run goes: DIR/check/<the run's rel>.
inline const std::string kCheckDir = "check/";
/// A run that ended without a finished record leaves its exit code here (DIR/<rel>/sweep.exit).
inline const std::string kExitFile = "sweep.exit";

/// One sweep's state, from the checks before anything starts to the outcome.
struct SweepRun {
  explicit SweepRun(const Options& o) : opt(o) {}

  const Options& opt;
  Sweep s;
  std::vector<Cell> cs;
  std::vector<std::map<std::string, std::string>> cell_values;
  std::map<std::string, std::string> fixed;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::size_t total = 0;
  fs::path dir;
  fs::path stored;
  std::string plan;
  std::vector<RunResult> results;
  std::vector<Task> todo;
  std::unique_ptr<Store> store;
  std::size_t kept = 0;
  bool tty = false;
  Clock::time_point t0;
  process::Pool pool;
  std::map<pid_t, Task> running;
  std::size_t next = 0, failures = 0, done_now = 0;
  int code = exit_code::kOk;
  bool changed = false;
  /// A Slurm array task: the runs only, no tables (the submitter collects them).
  bool task_mode = false;
  int stop_signal() const { return process::stop_requested(); }

  bool check();
  void print_plan() const;
  int open_folder();
  /// Every run of the plan (and, inprocess, the cross-checks), in plan order.
  std::vector<Task> all_tasks() const;
  /// The store made afresh from the run folders; the runs without a finished
  /// record go to `todo`. `collect`: a run that ended without one (sweep.exit)
  /// is recorded as failed instead (a job array's collection, not a resume).
  int keep_finished(bool collect = false);
  void start_runs();
  void reap_runs();
  int cross_check();
  int outcome();
  bool inprocess() const { return opt.engine == "inprocess"; }
  std::vector<Task> checks;  ///< inprocess: the runs run again as real processes
  std::size_t checks_done = 0;

  /// A run's result, with the sweep's windowed values of its metrics.csv.
  void record(const Task& t, RunResult r) {
    if (task_mode) return;
    const fs::path run = dir / t.rel;
    const std::string metrics = r.status == "completed" ? read_text(run_folder::path(run, run_folder::File::kMetrics)) : std::string();
    if (!metrics.empty()) add_windows(s, metrics, r);
    results.push_back(r);
    store->add(t.run_id, cs[static_cast<std::size_t>(t.cell)], r, cell_values[static_cast<std::size_t>(t.cell)], metrics);
  }
  void write_tables() {
    if (task_mode) return;
    write_atomic(dir / "results.csv", results_csv(s, cs, results));
    write_atomic(dir / "cells.csv", cells_csv(s, cs, results));
  }
  void progress() {
    const double el = std::chrono::duration<double>(Clock::now() - t0).count();
    const double per_min = el > 0 ? static_cast<double>(done_now) / (el / 60.0) : 0.0;
    const std::size_t left = total - results.size();
    char buf[256];
    std::snprintf(buf, sizeof buf, "sweep: %zu/%zu runs, %.1f runs/min, ETA %s, %zu failed, %zu running", results.size(),
                  total, per_min, done_now > 0 ? duration_text(static_cast<double>(left) / per_min * 60.0).c_str() : "?", failures, running.size());
    std::string line = buf;
    if (!checks.empty()) {
      line += ", cross-check " + std::to_string(checks_done) + "/" + std::to_string(checks.size()) + " (after the runs)";
    }
    if (task_mode) line = "task: " + line;
    if (tty) std::cout << "\r" << line << "\033[K" << std::flush;
    else std::cout << line << "\n" << std::flush;
  }
};

/// The runs of `r.todo`, `r.jobs` at a time, until all ended or a stop signal.
void run_todo(SweepRun& r);

}  // namespace swarm::sweep::detail
