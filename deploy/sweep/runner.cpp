#include "sweep/runner.hpp"
#include "common/run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "common/exit_codes.hpp"
#include "common/progress.hpp"
#include "common/text_file.hpp"
#include "scenario/scenario.hpp"
#include "process/process.hpp"
#include "sweep/slurm.hpp"
#include "sweep/sweep_run.hpp"
#include "sweep/store.hpp"
#include "sweep/sweep.hpp"

namespace swarm::sweep {
namespace {

namespace fs = std::filesystem;
using progress::duration_text;

}  // namespace

namespace detail {

std::string read_text(const fs::path& p) { return text_file::read_text_if(p).value_or(""); }

std::string default_dir() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return "runs/sweep-" + std::string(buf) + "-" + std::to_string(getpid());
}

namespace {
/// Whole-file equality (false when either is missing).
bool same_file(const fs::path& a, const fs::path& b) {
  return fs::exists(a) && fs::exists(b) && read_text(a) == read_text(b);
}
}  // namespace

/// Everything checked before anything starts; false (the error printed) on bad input.
bool SweepRun::check() {
  try {
    s = load(opt.file);
    if (opt.quick) apply_quick(s);
    add_sets(s, opt.set);
    if (opt.jobs) {
      if (*opt.jobs < 1 || *opt.jobs > 256) {
        throw ScenarioError("--jobs: key 'jobs': value '" + std::to_string(*opt.jobs) + "': out of range [1, 256]");
      }
      jobs = *opt.jobs;
    }
    if (opt.engine != "processes" && opt.engine != "inprocess") {
      throw ScenarioError("--engine: key 'engine': value '" + opt.engine + "': expected processes or inprocess");
    }
    if (opt.engine == "inprocess" && s.mode != "lockstep") {
      throw ScenarioError(opt.file + ": key 'mode': value '" + s.mode + "': --engine inprocess runs lockstep only");
    }
    if (opt.check_per_cell < 0) {
      throw ScenarioError("--check-per-cell: key 'check_per_cell': value '" + std::to_string(opt.check_per_cell) +
                          "': expected 0 or more");
    }
    cs = cells(s);
    for (const auto& c : cs) {
      try {
        const auto sc = scenario::load(s.base, overrides(s, c, s.seeds.front()));
        cell_values.push_back(main_values(scenario::to_yaml(sc)));
      } catch (const ScenarioError& e) {
        throw ScenarioError(opt.file + ": cell " + c.name + ": " + e.what());
      }
    }
    for (const auto& [k, v] : cell_values.front()) {
      bool same = k != "seed";
      for (const auto& m : cell_values) same = same && m.count(k) && m.at(k) == v;
      if (same) fixed[k] = v;
    }
  } catch (const ScenarioError& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    return false;
  }
  total = cs.size() * s.seeds.size();
  return true;
}

void SweepRun::print_plan() const {
  std::cout << "sweep " << opt.file << ": " << cs.size() << " cells x " << s.seeds.size() << " seeds = " << total
            << " runs, " << (s.steps ? std::to_string(*s.steps) : std::string("the scenario's")) << " steps, "
            << s.mode << (s.quick ? " (quick)" : "") << "\n";
  for (const auto& c : cs) {
    std::cout << "  " << c.name << ":";
    for (const auto& o : overrides(s, c, s.seeds.front())) {
      if (o.rfind("seed=", 0) != 0) std::cout << " " << o;
    }
    std::cout << "\n";
  }
}

/// The sweep folder: created, locked (one sweep per folder at a time), and holding this sweep or none.
int SweepRun::open_folder() {
  dir = opt.out ? fs::path(*opt.out) : fs::path(default_dir());
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    std::cerr << "swarm: --out: key 'out': value '" << dir.string() << "': cannot create the folder\n";
    return exit_code::kBadInput;
  }
  // One sweep per folder at a time.
  const int lock = open((dir / "sweep.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock < 0 || flock(lock, LOCK_EX | LOCK_NB) != 0) {
    std::cerr << "swarm: --out: key 'out': value '" << dir.string() << "': another sweep runs in this folder\n";
    return exit_code::kBadInput;
  }
  plan = plan_json(s, fixed);
  stored = dir / "sweep.json";
  if (fs::exists(stored)) {
    if (!opt.resume) {
      std::cerr << "swarm: --out: key 'out': value '" << dir.string()
                << "': holds a sweep already (use --resume, or another folder)\n";
      return exit_code::kBadInput;
    }
    if (const auto k = plan_mismatch(read_text(stored), plan); !k.empty()) {
      std::cerr << "swarm: " << opt.file << ": key '" << k << "': value differs from " << stored.string()
                << ": cannot resume another sweep\n";
      return exit_code::kBadInput;
    }
  }
  return exit_code::kOk;
}

std::vector<Task> SweepRun::all_tasks() const {
  std::vector<Task> tasks;
  for (const auto& c : cs) {
    for (auto seed : s.seeds) {
      tasks.push_back({static_cast<int>(tasks.size()) + 1, c.index, seed, run_rel_dir(c, seed)});
    }
  }
  if (inprocess()) {
    for (const auto& c : cs) {
      for (std::size_t k = 0; k < s.seeds.size() && k < static_cast<std::size_t>(opt.check_per_cell); ++k) {
        tasks.push_back({0, c.index, s.seeds[k], kCheckDir + run_rel_dir(c, s.seeds[k]), true});
      }
    }
  }
  return tasks;
}

/// The plan and the store written; the runs a former sweep finished kept, the others to do.
int SweepRun::keep_finished(bool collect) {
  try {
    if (!task_mode) {
      write_atomic(stored, plan);
      store = std::make_unique<Store>((dir / "sweep.sqlite").string(), s);
    }
    for (const auto& t : all_tasks()) {
      const std::string summary = read_text(run_folder::path(dir / t.rel, run_folder::File::kSummary));
      const bool done = !summary.empty() && finished(summary, t.seed, s.steps);
      if (t.check) {
        checks.push_back(t);
        if (done) ++checks_done;
        else todo.push_back(t);
      } else if (done) {
        record(t, result_from_summary(summary, t.cell, t.seed, t.rel));
      } else if (collect && fs::exists(dir / t.rel / kExitFile)) {
        ++failures;
        record(t, failed_result(t.cell, t.seed, t.rel, "failed"));
      } else {
        todo.push_back(t);
      }
    }
    write_tables();
  } catch (const std::exception& e) {
    std::cerr << "swarm: " << dir.string() << ": " << e.what() << "\n";
    return exit_code::kFailed;
  }
  kept = results.size();
  if (kept > 0 && !collect && !task_mode) {
    std::cout << "sweep " << dir.string() << ": " << kept << " of " << total << " runs already done\n";
  }
  return exit_code::kOk;
}

/// Starts runs up to `jobs` at once; a run that cannot start sets `code`.
void SweepRun::start_runs() {
  std::error_code ec;
  while (running.size() < static_cast<std::size_t>(jobs) && next < todo.size() && process::stop_requested() == 0) {
    const Task& t = todo[next++];
    const fs::path run = dir / t.rel;
    fs::remove_all(run, ec);
    fs::create_directories(run, ec);
    const bool floor = inprocess() && !t.check;
    std::vector<std::string> argv = {opt.swarm_exe, "run"};
    if (floor) argv = {fs::path(opt.swarm_exe).parent_path() / "swarm_floor"};
    if (s.base) argv.push_back(*s.base);
    argv.insert(argv.end(), {"--out", run.string()});
    if (!floor) argv.push_back("--quiet");
    for (const auto& o : overrides(s, cs[static_cast<std::size_t>(t.cell)], t.seed)) {
      argv.push_back("--set");
      argv.push_back(o);
    }
    try {
      running[pool.spawn(argv, run_folder::path(run, run_folder::File::kSweepLog).string())] = t;
    } catch (const std::exception& e) {
      std::cerr << "\nswarm sweep: " << e.what() << "\n";
      code = exit_code::kFailed;
      break;
    }
  }
}

/// Records the runs that exited (a failure of the tables sets `code`).
void SweepRun::reap_runs() {
  for (const auto& e : pool.reap()) {
    const auto it = running.find(e.pid);
    if (it == running.end()) continue;
    const Task t = it->second;
    running.erase(it);
    if (process::stop_requested() != 0) break;  // in flight: redone on --resume
    const fs::path run = dir / t.rel;
    const std::string summary = read_text(run_folder::path(run, run_folder::File::kSummary));
    if (t.check) {
      if (e.code != exit_code::kOk || !finished(summary, t.seed, s.steps)) {
        std::cerr << (tty ? "\n" : "") << "swarm sweep: " << run.string() << ": cross-check run exited with code "
                  << e.code << " (see " << run_folder::path(run, run_folder::File::kSweepLog).string() << ")\n";
        code = exit_code::kFailed;
      }
      ++checks_done;
      changed = true;
      continue;
    }
    try {
      if (e.code == exit_code::kOk && finished(summary, t.seed, s.steps)) {
        record(t, result_from_summary(summary, t.cell, t.seed, t.rel));
      } else {
        if (e.code == exit_code::kBadInput) {
          std::cerr << "\nswarm sweep: " << run.string() << ": swarm run rejected its input (see "
                    << run_folder::path(run, run_folder::File::kSweepLog).string() << ")\n";
          code = exit_code::kBadInput;
        } else {
          std::cerr << (tty ? "\n" : "") << "swarm sweep: " << run.string() << ": swarm run exited with code " << e.code
                    << " (see " << run_folder::path(run, run_folder::File::kSweepLog).string() << ")\n";
        }
        ++failures;
        std::ofstream(run / kExitFile) << e.code << "\n";
        record(t, failed_result(t.cell, t.seed, t.rel, "failed"));
      }
      ++done_now;
      write_tables();
    } catch (const std::exception& ex) {
      std::cerr << "\nswarm sweep: " << ex.what() << "\n";
      code = exit_code::kFailed;
    }
    changed = true;
  }
}

/// inprocess: each cross-check run against its in-process run, byte for byte;
/// check.csv lists them. Returns kFailed on any difference or missing run.
int SweepRun::cross_check() {
  std::string csv = "cell,seed,run_dir,check_dir,metrics_identical,poses_identical\n";
  int differ = 0;
  for (const auto& t : checks) {
    const std::string run_rel = t.rel.substr(kCheckDir.size());
    const fs::path a = dir / run_rel, b = dir / t.rel;
    const bool m = same_file(run_folder::path(a, run_folder::File::kMetrics), run_folder::path(b, run_folder::File::kMetrics));
    const bool p = same_file(run_folder::path(a, run_folder::File::kPoses), run_folder::path(b, run_folder::File::kPoses));
    csv += cs[static_cast<std::size_t>(t.cell)].name + "," + std::to_string(t.seed) + "," + run_rel + "," + t.rel +
           "," + (m ? "1" : "0") + "," + (p ? "1" : "0") + "\n";
    if (!m || !p) {
      ++differ;
      std::cerr << "swarm sweep: cross-check: " << a.string() << ": the in-process "
                << run_folder::name(!m ? run_folder::File::kMetrics : run_folder::File::kPoses) << " differs from the multi-process run's in " << b.string() << "\n";
    }
  }
  write_atomic(dir / "check.csv", csv);
  std::cout << "sweep " << dir.string() << ": cross-check: " << checks.size() << " runs compared with multi-process runs, "
            << differ << " differ (check.csv)\n";
  return differ > 0 ? exit_code::kFailed : exit_code::kOk;
}

/// After the loop: interrupted, failed, or done.
int SweepRun::outcome() {
  if (process::stop_requested() != 0 || code != exit_code::kOk) {
    pool.stop_all(30.0);
    try {
      write_tables();
    } catch (const std::exception&) {
    }
    if (tty) std::cout << "\n";
    if (code != exit_code::kOk) return code;
    std::cerr << "swarm sweep: interrupted: " << results.size() << " of " << total
              << " runs done (go on with: swarm sweep " << opt.file << " --out " << dir.string() << " --resume)\n";
    return exit_code::kInterrupted;
  }
  if (changed) progress();
  if (tty) std::cout << "\n";
  const double el = std::chrono::duration<double>(Clock::now() - t0).count();
  std::cout << "sweep " << dir.string() << ": " << total << " runs (" << done_now << " now, " << kept << " kept), "
            << failures << " failed, " << duration_text(el) << ", engine " << opt.engine
            << "; results.csv, cells.csv, sweep.sqlite\n";
  const int checked = inprocess() && !checks.empty() ? cross_check() : exit_code::kOk;
  return failures > 0 || checked != exit_code::kOk ? exit_code::kFailed : exit_code::kOk;
}

void run_todo(SweepRun& r) {
  r.t0 = Clock::now();
  while ((r.next < r.todo.size() || !r.running.empty()) && process::stop_requested() == 0) {
    r.start_runs();
    if (r.code != exit_code::kOk) break;
    if (r.changed) r.progress();  // after the next runs started: "running" counts them
    r.changed = false;
    r.reap_runs();
    if (r.code != exit_code::kOk) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace detail

using detail::SweepRun;

CLI::App* add_command(CLI::App& app, Options& opt) {
  auto* c = app.add_subcommand("sweep", "many swarm runs over a grid of scenario values: results.csv, cells.csv, sweep.sqlite");
  c->add_option("sweep_file", opt.file, "SWEEP.yaml (see deploy/experiments/)")->required();
  c->add_option("--out", opt.out, "sweep folder (default runs/sweep-<time>-<pid>)");
  c->add_option("--jobs", opt.jobs, "swarm runs at once (default: the number of cores)");
  c->add_flag("--resume", opt.resume, "go on in a sweep folder: finished runs are kept, the others run");
  c->add_flag("--quick", opt.quick, "the file's quick seeds and steps (default: 2 seeds, at most 5000 steps)");
  c->add_option("--set", opt.set, "set a scenario key for every run: key=value (value read as YAML); repeatable");
  c->add_flag("--dry-run", opt.dry_run, "check every cell's scenario and print the plan; start nothing");
  c->add_option("--engine", opt.engine,
                "processes (default: every run a real swarm run) or inprocess (swarm_floor: the same cores in one "
                "process, cross-checked against real runs)");
  c->add_option("--check-per-cell", opt.check_per_cell,
                "inprocess: runs per cell re-run as real multi-process runs and compared byte for byte (default 1; 0: none)");
  c->add_flag("--slurm", opt.slurm,
              "submit the sweep as one sbatch job array (DIR must be on storage every node shares); waits and shows "
              "progress unless --no-wait");
  c->add_option("--chunk", opt.chunk, "--slurm: runs per array task (default: the sweep file's slurm.chunk, else 8)")
      ->check(CLI::Range(1, 100000));
  c->add_option("--array-parallel", opt.array_parallel,
                "--slurm: array tasks at once (default: the sweep file's slurm.parallel, else no limit)")
      ->check(CLI::Range(1, 100000));
  c->add_option("--slurm-opt", opt.slurm_opt,
                "--slurm: an sbatch option, as given (--partition=main, --time=2:00:00, --account=X); repeatable")
      ->allow_extra_args(false);
  c->add_flag("--no-wait", opt.no_wait, "--slurm: print the job id and return at once (then: swarm sweep DIR --status)");
  c->add_flag("--status", opt.status,
              "swarm sweep DIR --status: the job array's progress, its failed tasks and their logs; the tables collected");
  c->add_option("--slurm-task", opt.slurm_task, "internal: run one array task of a submission (DIR/slurm/submit-N.json)")
      ->group("");
  return c;
}

int sweep(const Options& opt) {
  if (!opt.slurm_task.empty()) return slurm_task(opt);
  if (opt.status) return slurm_status(opt);
  if (opt.slurm) return slurm_submit(opt);
  for (const auto& [set, name] : {std::pair{opt.no_wait, "--no-wait"}, {!opt.slurm_opt.empty(), "--slurm-opt"},
                                  {opt.chunk.has_value(), "--chunk"}, {opt.array_parallel.has_value(), "--array-parallel"}}) {
    if (set) {
      std::cerr << "swarm: " << name << ": only with --slurm\n";
      return exit_code::kBadInput;
    }
  }
  SweepRun r(opt);
  if (!r.check()) return exit_code::kBadInput;
  if (opt.dry_run) {
    r.print_plan();
    return exit_code::kOk;
  }
  if (const int code = r.open_folder(); code != exit_code::kOk) return code;
  if (const int code = r.keep_finished(); code != exit_code::kOk) return code;

  process::record_stop_signals();
  r.tty = isatty(STDOUT_FILENO) != 0;
  run_todo(r);
  return r.outcome();
}

}  // namespace swarm::sweep
