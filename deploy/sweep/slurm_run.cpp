// `swarm sweep --slurm`, the edge: the submission (checks, DIR/slurm/submit-N.json
// and its batch script, sbatch), the wait (squeue and the run folders as they
// fill), `swarm sweep DIR --status`, and one array task (`--slurm-task`),
// which runs its chunk of the runs with the node's cores. The tables
// (results.csv, cells.csv, sweep.sqlite) are made only here, by the submitter
// or --status, from the run folders: the tasks write run folders only.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "common/exit_codes.hpp"
#include "common/run_folder.hpp"
#include "common/provenance.hpp"
#include "process/process.hpp"
#include "sweep/runner.hpp"
#include "sweep/slurm.hpp"
#include "sweep/sweep_run.hpp"

namespace swarm::sweep {
namespace {

namespace fs = std::filesystem;
using detail::read_text;
using detail::SweepRun;
using detail::Task;
using detail::write_atomic;
using Clock = std::chrono::steady_clock;

constexpr double kCommandTimeout = 60.0;  // squeue, sbatch, scancel on a busy controller

std::string host_name() {
  char buf[256] = {0};
  gethostname(buf, sizeof buf - 1);
  return buf;
}

std::string sh_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

using slurm::last_line;

/// DIR/slurm/jobs.csv: one row per submission (job, submission, tasks, runs, submitted_at).
struct Job {
  std::string id;
  int submission = 0;
  int tasks = 0;
  int runs = 0;
};
std::vector<Job> read_jobs(const fs::path& dir) {
  std::vector<Job> jobs;
  std::istringstream in(read_text(dir / "slurm" / "jobs.csv"));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string f[4];
    for (auto& x : f) std::getline(row, x, ',');
    try {
      jobs.push_back({f[0], std::stoi(f[1]), std::stoi(f[2]), std::stoi(f[3])});
    } catch (const std::exception&) {
    }
  }
  return jobs;
}

/// squeue's view of a job array: index -> state; nullopt when squeue failed.
std::optional<std::map<int, std::string>> queued(const std::string& job) {
  const auto c = process::capture({"squeue", "-h", "-r", "-j", job, "-o", "%i %T"}, kCommandTimeout);
  if (c.code != 0) {
    // A job the controller has forgotten is no longer queued.
    if (c.err.find("Invalid job id") != std::string::npos) return std::map<int, std::string>{};
    return std::nullopt;
  }
  return slurm::parse_squeue(c.out);
}

fs::path task_log(const fs::path& dir, const std::string& job, int i) {
  return dir / "slurm" / ("task-" + job + "_" + std::to_string(i) + ".log");
}
fs::path task_end(const fs::path& dir, const std::string& job, int i) {
  return dir / "slurm" / ("task-" + job + "_" + std::to_string(i) + ".end");
}

/// A submission's options back from DIR/slurm/submit-N.json.
Options options_of(const nlohmann::json& j, const Options& base) {
  Options o = base;
  o.file = j.at("sweep_file").get<std::string>();
  o.out = j.at("dir").get<std::string>();
  o.quick = j.at("quick").get<bool>();
  o.set = j.at("set").get<std::vector<std::string>>();
  o.engine = j.at("engine").get<std::string>();
  o.check_per_cell = j.at("check_per_cell").get<int>();
  if (j.contains("jobs") && !j.at("jobs").is_null()) o.jobs = j.at("jobs").get<int>();
  o.resume = true;
  return o;
}

/// How each run of the plan stands in the folder: done, failed, or not (yet) run.
struct Counts {
  std::size_t done = 0, failed = 0, left = 0;
};
Counts count_runs(const SweepRun& r) {
  Counts c;
  for (const auto& t : r.all_tasks()) {
    const std::string summary = read_text(run_folder::path(r.dir / t.rel, run_folder::File::kSummary));
    if (!summary.empty() && finished(summary, t.seed, r.s.steps)) ++c.done;
    else if (fs::exists(r.dir / t.rel / detail::kExitFile)) ++c.failed;
    else ++c.left;
  }
  return c;
}

/// The array's tasks, one line each for those that failed or were lost; returns how many did.
struct TaskReport {
  int running = 0, pending = 0, done = 0, failed = 0, lost = 0;
  std::vector<std::string> lines;  ///< the failed and lost tasks, with their logs
};
TaskReport report_tasks(const fs::path& dir, const Job& job, const std::map<int, std::string>& q) {
  TaskReport rep;
  for (int i = 0; i < job.tasks; ++i) {
    const std::string name = "task " + std::to_string(i) + " (" + job.id + "_" + std::to_string(i) + ")";
    const fs::path log = task_log(dir, job.id, i);
    if (const auto it = q.find(i); it != q.end()) {
      if (it->second == "PENDING") ++rep.pending;
      else ++rep.running;
      continue;
    }
    const auto end = slurm::parse_end(read_text(task_end(dir, job.id, i)));
    std::string why;
    if (end && end->code == 0) {
      ++rep.done;
      continue;
    }
    if (end) {
      ++rep.failed;
      why = (end->code == exit_code::kInterrupted ? "stopped (scancel or a signal)" : "failed (exit " + std::to_string(end->code) + ")") +
            " on " + end->host;
    } else {
      ++rep.lost;
      why = "lost: no end record (cancelled before it started, killed, or its node failed)";
    }
    std::string line = "  " + name + ": " + why + ": log " + log.string();
    const std::string said = last_line(read_text(log));
    if (!said.empty()) line += ": " + said;
    rep.lines.push_back(line);
  }
  return rep;
}

/// The sweep folder's lock (one sweep per folder at a time); -1 when another holds it.
int try_lock(const fs::path& dir) {
  const int fd = open((dir / "sweep.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return -1;
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

/// The status lines of the folder and the latest job; its exit code (0 all
/// runs done, 1 some failed or lost, 3 the array still in the queue).
int print_status(SweepRun& r, const Job& job, const std::map<int, std::string>& q, bool tables) {
  const Counts c = count_runs(r);
  const TaskReport t = report_tasks(r.dir, job, q);
  std::cout << "sweep " << r.dir.string() << ": job " << job.id << " (submission " << job.submission << ", " << job.tasks
            << " array tasks): " << c.done << " of " << r.all_tasks().size() << " runs done, " << c.failed << " failed, "
            << c.left << " not run; tasks: " << t.running << " running, " << t.pending << " pending, " << t.done
            << " done, " << t.failed << " failed, " << t.lost << " lost" << (tables ? "; results.csv, cells.csv, sweep.sqlite" : "") << "\n";
  for (const auto& l : t.lines) std::cout << l << "\n";
  if (t.running + t.pending > 0) return 3;
  if (c.failed > 0 || c.left > 0 || t.failed + t.lost > 0) {
    if (c.left > 0 || c.failed > 0) {
      std::cout << "  go on with: swarm sweep " << r.opt.file << " --out " << r.dir.string() << " --slurm --resume\n";
    }
    return exit_code::kFailed;
  }
  return exit_code::kOk;
}

/// The tables made afresh from the run folders (plan order), as --resume would.
bool collect(SweepRun& r) {
  r.results.clear();
  r.todo.clear();
  r.checks.clear();
  r.checks_done = 0;
  r.failures = 0;
  if (r.keep_finished(true) != exit_code::kOk) return false;
  if (r.inprocess() && !r.checks.empty() && r.checks_done == r.checks.size()) r.cross_check();
  return true;
}

std::string random_token() {
  std::random_device rd;
  std::ostringstream s;
  s << std::hex << rd() << rd();
  return s.str();
}

/// The sbatch options and Slurm's client commands, before anything is made:
/// kOk, or a line said and the exit code.
int check_slurm_tools(const Options& opt) {
  for (const auto& o : opt.slurm_opt) {
    if (o.rfind("-", 0) != 0) {
      std::cerr << "swarm: --slurm-opt: value '" << o << "': expected an sbatch option (starting with -); nothing submitted\n";
      return exit_code::kBadInput;
    }
  }
  for (const char* tool : {"sbatch", "squeue", "scancel"}) {
    if (process::find_program(tool).empty()) {
      std::cerr << "swarm: --slurm: " << tool << " not found in PATH (Slurm's client commands: Debian's slurm-client, or the "
                << "cluster's module); nothing submitted\n";
      return exit_code::kBadInput;
    }
  }
  return exit_code::kOk;
}

/// A job array of this folder still in the queue would run the same runs twice.
int check_not_queued(const SweepRun& r) {
  for (const auto& j : read_jobs(r.dir)) {
    const auto q = queued(j.id);
    if (!q) {
      std::cerr << "swarm: --slurm: squeue does not answer (is the cluster up?); nothing submitted\n";
      return exit_code::kFailed;
    }
    if (!q->empty()) {
      std::cerr << "swarm: --out: key 'out': value '" << r.dir.string() << "': job " << j.id
                << " of this sweep is still in the queue (scancel " << j.id << ", or wait: swarm sweep " << r.dir.string()
                << " --status); nothing submitted\n";
      return exit_code::kBadInput;
    }
  }
  return exit_code::kOk;
}

/// The options, checked by sbatch itself without submitting anything.
int check_sbatch_accepts(slurm::Submit sub) {
  sub.script = "/bin/true";
  sub.tasks = 1;
  sub.test_only = true;
  auto argv = slurm::sbatch_argv(sub);
  argv.back() = "--wrap=true";
  const auto c = process::capture(argv, kCommandTimeout);
  if (c.code != 0) {
    const std::string why = last_line(c.err.empty() ? c.out : c.err);
    std::cerr << "swarm: --slurm-opt: sbatch refuses the job (" << (why.empty() ? "exit " + std::to_string(c.code) : why)
              << "); nothing submitted\n";
    return exit_code::kBadInput;
  }
  return exit_code::kOk;
}

/// Submission `submission`'s task file (which runs each array task takes) and the
/// script every task runs. Throws std::runtime_error (text_file::write_atomic).
void write_submission(const SweepRun& r, const Options& opt, const std::vector<std::vector<int>>& parts,
                      int submission, const fs::path& spec, const fs::path& script) {
  nlohmann::json j;
  j["sweep_file"] = opt.file;
  j["dir"] = r.dir.string();
  j["quick"] = opt.quick;
  j["set"] = opt.set;
  j["engine"] = opt.engine;
  j["check_per_cell"] = opt.check_per_cell;
  j["jobs"] = opt.jobs ? nlohmann::json(*opt.jobs) : nlohmann::json();
  j["version"] = provenance::version_line("swarm");
  j["swarm"] = opt.swarm_exe;
  j["submitted_from"] = host_name();
  j["token"] = random_token();
  j["chunks"] = nlohmann::json::array();
  for (const auto& p : parts) {
    nlohmann::json c = nlohmann::json::array();
    for (int k : p) c.push_back(r.todo[static_cast<std::size_t>(k)].rel);
    j["chunks"].push_back(c);
  }
  write_atomic(spec, j.dump(1) + "\n");
  write_atomic(script, "#!/bin/sh\n# swarm sweep --slurm: one array task of submission " + std::to_string(submission) +
                           " of " + r.dir.string() + "\nexec " + sh_quote(opt.swarm_exe) + " sweep " + sh_quote(r.dir.string()) +
                           " --slurm-task " + sh_quote(spec.string()) + "\n");
  fs::permissions(script, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
}

/// The wait for job `me`: the run folders as they fill (the tables rewritten as
/// runs finish), squeue for its tasks; then the tables and the status.
int wait_for_job(SweepRun& r, const Job& me) {
  const std::string& job = me.id;
  process::record_stop_signals();
  r.tty = isatty(STDOUT_FILENO) != 0;
  r.t0 = Clock::now();
  std::vector<bool> seen(r.todo.size(), false);
  std::map<int, std::string> q;
  int empty_polls = 0;
  auto last_q = Clock::now() - std::chrono::hours(1);
  bool cancelled = false;
  for (;;) {
    if (process::stop_requested() != 0 && !cancelled) {
      cancelled = true;
      process::capture({"scancel", job}, kCommandTimeout);
      std::cerr << (r.tty ? "\n" : "") << "swarm sweep: interrupted: job " << job << " cancelled (scancel " << job << ")\n";
    }
    for (std::size_t k = 0; k < r.todo.size(); ++k) {
      if (seen[k]) continue;
      const Task& t = r.todo[k];
      const std::string summary = read_text(run_folder::path(r.dir / t.rel, run_folder::File::kSummary));
      const bool done = !summary.empty() && finished(summary, t.seed, r.s.steps);
      const bool failed = !done && fs::exists(r.dir / t.rel / detail::kExitFile);
      if (!done && !failed) continue;
      seen[k] = true;
      if (t.check) {
        ++r.checks_done;
      } else {
        try {
          if (done) r.record(t, result_from_summary(summary, t.cell, t.seed, t.rel));
          else {
            ++r.failures;
            r.record(t, failed_result(t.cell, t.seed, t.rel, "failed"));
          }
          r.write_tables();
        } catch (const std::exception& e) {
          std::cerr << "\nswarm sweep: " << e.what() << "\n";
        }
      }
      ++r.done_now;
      r.changed = true;
    }
    if (Clock::now() - last_q > std::chrono::seconds(2)) {
      last_q = Clock::now();
      if (const auto now = queued(job)) {
        q = *now;
        empty_polls = q.empty() ? empty_polls + 1 : 0;
      }
      int running = 0;
      for (const auto& [i, st] : q) running += st == "RUNNING" ? 1 : 0;
      r.running.clear();
      if (r.changed || r.tty) {
        r.progress();
        if (!r.tty) std::cout << "sweep: job " << job << ": " << running << " tasks running, " << q.size() - static_cast<std::size_t>(running) << " pending\n";
      }
      r.changed = false;
      if (empty_polls >= 2) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (r.tty) std::cout << "\n";
  collect(r);
  const int code = print_status(r, me, {}, true);
  if (cancelled) return exit_code::kInterrupted;
  return code;
}


}  // namespace

int slurm_submit(const Options& opt_in) {
  Options opt = opt_in;
  if (opt.out) opt.out = fs::absolute(*opt.out).lexically_normal().string();
  else opt.out = fs::absolute(detail::default_dir()).lexically_normal().string();
  opt.file = fs::absolute(opt.file).lexically_normal().string();
  SweepRun r(opt);
  if (!r.check()) return exit_code::kBadInput;
  const int chunk = opt.chunk ? *opt.chunk : r.s.slurm_chunk ? *r.s.slurm_chunk : slurm::kDefaultChunk;
  const std::optional<int> parallel = opt.array_parallel ? opt.array_parallel : r.s.slurm_parallel;
  std::vector<std::string> sbatch_opts = r.s.slurm_options;
  sbatch_opts.insert(sbatch_opts.end(), opt.slurm_opt.begin(), opt.slurm_opt.end());
  if (const int code = check_slurm_tools(opt); code != exit_code::kOk) return code;
  if (opt.dry_run) {
    r.print_plan();
    return exit_code::kOk;
  }
  if (const int code = r.open_folder(); code != exit_code::kOk) return code;
  if (const int code = check_not_queued(r); code != exit_code::kOk) return code;
  const fs::path sdir = r.dir / "slurm";
  std::error_code ec;
  fs::create_directories(sdir, ec);
  slurm::Submit sub;
  sub.options = sbatch_opts;
  sub.parallel = parallel;
  sub.log_pattern = (sdir / "task-%A_%a.log").string();
  if (const int code = check_sbatch_accepts(sub); code != exit_code::kOk) return code;
  if (const int code = r.keep_finished(); code != exit_code::kOk) return code;
  if (r.todo.empty()) {
    std::cout << "sweep " << r.dir.string() << ": every run is done; nothing submitted\n";
    collect(r);
    return r.failures > 0 ? exit_code::kFailed : exit_code::kOk;
  }
  const auto parts = slurm::chunks(static_cast<int>(r.todo.size()), chunk);
  const int submission = static_cast<int>(read_jobs(r.dir).size()) + 1;
  const fs::path spec = sdir / ("submit-" + std::to_string(submission) + ".json");
  const fs::path script = sdir / ("submit-" + std::to_string(submission) + ".sh");
  try {
    write_submission(r, opt, parts, submission, spec, script);
  } catch (const std::exception& e) {
    std::cerr << "swarm: " << r.dir.string() << ": " << e.what() << "; nothing submitted\n";
    return exit_code::kFailed;
  }
  sub.test_only = false;
  sub.tasks = static_cast<int>(parts.size());
  sub.script = script.string();
  const auto c = process::capture(slurm::sbatch_argv(sub), kCommandTimeout);
  const std::string job = slurm::parse_job_id(c.out);
  if (c.code != 0 || job.empty()) {
    std::cerr << "swarm: sbatch: " << last_line(c.err + "\n" + c.out) << " (exit " << c.code << "); nothing submitted\n";
    return exit_code::kFailed;
  }
  {
    const bool fresh = !fs::exists(sdir / "jobs.csv");
    std::ofstream jobs(sdir / "jobs.csv", std::ios::app);
    if (fresh) jobs << "job,submission,tasks,runs,submitted_at\n";
    jobs << job << "," << submission << "," << parts.size() << "," << r.todo.size() << "," << std::time(nullptr) << "\n";
  }
  std::cout << "sweep " << r.dir.string() << ": job " << job << " submitted: " << parts.size() << " array tasks of up to "
            << chunk << " runs (" << r.todo.size() << " runs" << (r.kept > 0 ? ", " + std::to_string(r.kept) + " kept" : "")
            << "); logs " << (sdir / ("task-" + job + "_N.log")).string() << "\n"
            << std::flush;
  if (opt.no_wait) {
    std::cout << job << "\n";
    return exit_code::kOk;
  }
  return wait_for_job(r, Job{job, submission, static_cast<int>(parts.size()), static_cast<int>(r.todo.size())});
}

int slurm_status(const Options& opt) {
  const fs::path dir = fs::absolute(opt.file).lexically_normal();
  const auto jobs = read_jobs(dir);
  if (!fs::is_directory(dir) || jobs.empty()) {
    std::cerr << "swarm: --status: value '" << opt.file << "': not a sweep folder submitted with --slurm (no "
              << (dir / "slurm" / "jobs.csv").string() << ")\n";
    return exit_code::kBadInput;
  }
  const Job job = jobs.back();
  const fs::path spec = dir / "slurm" / ("submit-" + std::to_string(job.submission) + ".json");
  Options o;
  try {
    o = options_of(nlohmann::json::parse(read_text(spec)), opt);
  } catch (const std::exception& e) {
    std::cerr << "swarm: " << spec.string() << ": cannot read the submission: " << e.what() << "\n";
    return exit_code::kFailed;
  }
  SweepRun r(o);
  if (!r.check()) return exit_code::kBadInput;
  r.dir = dir;
  r.stored = dir / "sweep.json";
  r.plan = plan_json(r.s, r.fixed);
  const auto q = queued(job.id);
  if (!q) std::cerr << "swarm sweep: squeue does not answer: the tasks' states are from their end records only\n";
  // The tables, unless a waiting `swarm sweep --slurm` holds the folder (it keeps them itself).
  const int lock = try_lock(dir);
  bool tables = false;
  if (lock >= 0) {
    tables = collect(r);
    close(lock);
  }
  return print_status(r, job, q ? *q : std::map<int, std::string>{}, tables);
}

int slurm_task(const Options& opt) {
  const std::string host = host_name();
  const char* job_env = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* index_env = std::getenv("SLURM_ARRAY_TASK_ID");
  const std::string job = job_env != nullptr ? job_env : std::to_string(getpid());
  int index = 0;
  try {
    index = index_env != nullptr ? std::stoi(index_env) : 0;
  } catch (const std::exception&) {
  }
  const std::string me = "swarm sweep: task " + job + "_" + std::to_string(index) + " on " + host;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_text(opt.slurm_task));
  } catch (const std::exception&) {
    std::cerr << me << ": cannot read " << opt.slurm_task
              << ": the sweep folder must be on storage every node shares (the same path on every node)\n";
    return exit_code::kFailed;
  }
  const fs::path dir = j.value("dir", std::string());
  const fs::path end_file = task_end(dir, job, index);
  slurm::TaskEnd end;
  end.host = host;
  auto finish = [&](int code) {
    end.code = code;
    try {
      write_atomic(end_file, slurm::end_line(end));
    } catch (const std::exception&) {
    }
    return code;
  };
  if (j.value("version", std::string()) != provenance::version_line("swarm")) {
    std::cerr << me << ": this node's swarm is another build (" << provenance::version_line("swarm") << ", the submitter's "
              << j.value("version", std::string("?")) << "): the same build must be on every node\n";
    return finish(exit_code::kBadInput);
  }
  const auto chunks = j.value("chunks", nlohmann::json::array());
  if (index < 0 || static_cast<std::size_t>(index) >= chunks.size()) {
    std::cerr << me << ": no chunk " << index << " in " << opt.slurm_task << "\n";
    return finish(exit_code::kBadInput);
  }
  std::set<std::string> mine;
  for (const auto& rel : chunks[static_cast<std::size_t>(index)]) mine.insert(rel.get<std::string>());
  Options o = options_of(j, opt);
  o.swarm_exe = opt.swarm_exe;
  SweepRun r(o);
  r.task_mode = true;
  if (!r.check()) return finish(exit_code::kBadInput);
  r.dir = dir;
  if (const auto k = plan_mismatch(read_text(dir / "sweep.json"), plan_json(r.s, r.fixed)); !k.empty()) {
    std::cerr << me << ": " << o.file << ": key '" << k << "': differs from " << (dir / "sweep.json").string()
              << " (the sweep file changed since the submission)\n";
    return finish(exit_code::kBadInput);
  }
  // Shared and writable here: every run folder of the chunk.
  for (const auto& t : r.all_tasks()) {
    if (!mine.count(t.rel)) continue;
    const std::string summary = read_text(run_folder::path(dir / t.rel, run_folder::File::kSummary));
    if (!summary.empty() && finished(summary, t.seed, r.s.steps)) {
      ++end.completed;
      continue;
    }
    const fs::path run = dir / t.rel;
    std::error_code ec;
    fs::create_directories(run, ec);
    const fs::path probe = run / (".probe-" + host);
    {
      std::ofstream p(probe);
      p << "probe\n";
      p.flush();
      if (ec || !p) {
        const std::string why = ec ? ec.message() : std::string(std::strerror(errno));
        std::cerr << me << ": cannot write " << run.string() << " (" << why
                  << "): the sweep folder must be on storage every node shares and may write\n";
        return finish(exit_code::kFailed);
      }
    }
    fs::remove(probe, ec);
    r.todo.push_back(t);
  }
  if (o.jobs) {
    r.jobs = *o.jobs;
  } else {
    for (const char* v : {"SLURM_CPUS_PER_TASK", "SLURM_CPUS_ON_NODE"}) {
      const char* x = std::getenv(v);
      if (x == nullptr) continue;
      try {
        r.jobs = std::max(1, std::stoi(x));
        break;
      } catch (const std::exception&) {
      }
    }
  }
  r.total = r.todo.size();
  std::cout << me << ": " << r.todo.size() << " runs, " << r.jobs << " at once, in " << dir.string() << "\n" << std::flush;
  process::record_stop_signals();
  detail::run_todo(r);
  const std::size_t in_flight = r.running.size() + (r.todo.size() - r.next);
  if (process::stop_requested() != 0 || r.code != exit_code::kOk) r.pool.stop_all(30.0);
  for (const auto& t : r.todo) {
    const std::string summary = read_text(run_folder::path(dir / t.rel, run_folder::File::kSummary));
    if (!summary.empty() && finished(summary, t.seed, r.s.steps)) ++end.completed;
  }
  end.failed = static_cast<int>(r.failures);
  end.interrupted = static_cast<int>(in_flight);
  std::cout << me << ": " << end.completed << " completed, " << end.failed << " failed, " << end.interrupted
            << " not finished\n";
  if (process::stop_requested() != 0) return finish(exit_code::kInterrupted);
  if (r.code != exit_code::kOk) return finish(r.code);
  return finish(end.failed > 0 ? exit_code::kFailed : exit_code::kOk);
}

}  // namespace swarm::sweep
