// `swarm sweep SWEEP.yaml [--out DIR] [--jobs J] [--resume] [--quick] [--set k=v ...] [--dry-run]
//  [--engine processes|inprocess] [--check-per-cell N]
//  [--slurm [--chunk N] [--array-parallel P] [--slurm-opt OPT ...] [--no-wait]]` and `swarm sweep DIR --status`:
// the process part. Every run is a real `swarm run` (or, --engine inprocess, a
// swarm_floor run, cross-checked against real runs in DIR/check/) into
// DIR/runs/<cell>/<seed>/; results.csv, cells.csv and sweep.sqlite are rewritten
// as runs finish; check.csv lists the cross-checks.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace swarm::sweep {

struct Options {
  std::string file;                 ///< SWEEP.yaml
  std::optional<std::string> out;   ///< DIR (default runs/sweep-<time>-<pid>)
  std::optional<int> jobs;          ///< runs at once (default: the number of cores)
  bool resume = false;
  bool quick = false;
  bool dry_run = false;             ///< check every cell's scenario, print the plan, start nothing
  std::vector<std::string> set;     ///< --set for every run
  std::string swarm_exe;            ///< the launcher to run
  /// processes: every run a real `swarm run`; inprocess: every run through
  /// swarm_floor (the same cores in one process, records byte-identical).
  std::string engine = "processes";
  /// inprocess: runs per cell (its first seeds) run again as real multi-process
  /// runs into DIR/check/, whose metrics.csv and poses.csv must equal the
  /// in-process ones byte for byte (any difference fails the sweep); 0: none.
  int check_per_cell = 1;

  // --slurm: one sbatch job array (slurm_run.cpp).
  bool slurm = false;
  bool no_wait = false;             ///< --slurm: print the job id and return at once
  bool status = false;              ///< `swarm sweep DIR --status`: the job array's state, the tables collected
  std::optional<int> chunk;         ///< runs per array task (default slurm.chunk, else 8)
  std::optional<int> array_parallel;  ///< array tasks at once (default slurm.parallel, else no limit)
  std::vector<std::string> slurm_opt;  ///< passed to sbatch as they are
  std::string slurm_task;           ///< internal: run one array task of this submission file
};

/// Registers `sweep` on the launcher's command line.
CLI::App* add_command(CLI::App& app, Options& opt);

/// Returns 0 every run completed, 1 some run failed, 2 bad input (nothing started), 130 interrupted.
int sweep(const Options& opt);

/// The Slurm forms of sweep() (slurm_run.cpp): submit the job array (and wait,
/// unless no_wait), report on it (--status), or run one of its tasks.
int slurm_submit(const Options& opt);
int slurm_status(const Options& opt);
int slurm_task(const Options& opt);

}  // namespace swarm::sweep
