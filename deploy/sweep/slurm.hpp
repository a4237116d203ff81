// `swarm sweep --slurm`, its pure part: how the runs of a sweep become the
// tasks of one sbatch job array, the sbatch command line, and what squeue and
// a task's end record say. No processes, no files here (slurm_run.cpp is the edge).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace swarm::sweep::slurm {

/// The default runs per array task.
inline constexpr int kDefaultChunk = 8;

/// Items 0..n-1 in consecutive chunks of `size` (the last one shorter): task i runs chunks[i].
std::vector<std::vector<int>> chunks(int n, int size);

/// sbatch's --array value for `tasks` tasks (indices 0..tasks-1), at most
/// `parallel` at once: "0-9" or "0-9%4".
std::string array_spec(int tasks, std::optional<int> parallel);

/// What a submission asks of sbatch.
struct Submit {
  std::string script;                ///< the batch script (its path)
  std::string log_pattern;           ///< --output: DIR/slurm/task-%A_%a.log
  std::string job_name = "swarm-sweep";
  int tasks = 1;
  std::optional<int> parallel;
  std::vector<std::string> options;  ///< the sweep file's slurm.options, then --slurm-opt's
  bool test_only = false;            ///< sbatch --test-only: checks the options, submits nothing
};

/// True when `options` choose the task's CPUs themselves (--cpus-per-task, -c,
/// --exclusive, --ntasks-per-node ...): then the default --exclusive is not added.
bool options_choose_cpus(const std::vector<std::string>& options);

/// The sbatch command line: --parsable, one node and one task per array task,
/// the whole node (--exclusive) unless the options choose the CPUs, the
/// array, the log pattern, then the options as given, then the script.
std::vector<std::string> sbatch_argv(const Submit& s);

/// The last non-empty line of `text` (a command's reason), without a trailing '\r'; "" when none.
std::string last_line(const std::string& text);

/// The job id of `sbatch --parsable` output ("123" or "123;cluster"); "" when none.
std::string parse_job_id(const std::string& out);

/// Array indices of one squeue job id field: "12_3" -> {3}, "12_[4-6,9%2]" -> {4, 5, 6, 9};
/// a job id without "_" (the array not yet split) -> empty.
std::vector<int> array_indices(const std::string& job_id_field);

/// squeue -h -o "%i %T" output of one job array: array index -> state
/// (PENDING, RUNNING, ...). A line of a not yet split array gives its pending indices.
std::map<int, std::string> parse_squeue(const std::string& out);

/// A task's end record (DIR/slurm/task-J_I.end), one line:
/// "exit CODE host HOST completed C failed F interrupted N".
struct TaskEnd {
  int code = 0;
  std::string host;
  int completed = 0, failed = 0, interrupted = 0;
};
std::string end_line(const TaskEnd& e);
/// Parses end_line's text; nullopt when it is not one.
std::optional<TaskEnd> parse_end(const std::string& text);

}  // namespace swarm::sweep::slurm
