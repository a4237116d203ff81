// swarm: the launcher (README "Running a swarm"). `swarm run` starts a world, a monitor and
// one agent process per robot, and stops them all.
#include <CLI/CLI.hpp>
#include <common/cli.hpp>
#include <common/suggest.hpp>

#include <unistd.h>

#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "common/exit_codes.hpp"
#include "evolve/evolve.hpp"
#include "launcher/agents.hpp"
#include "launcher/export_mcap.hpp"
#include "launcher/fault_cli.hpp"
#include "launcher/run.hpp"
#include "scenario/scenario.hpp"
#include "sweep/runner.hpp"
#include "placement/placement.hpp"

namespace {

/// `swarm run`'s command line: its options, and the named ones that are --set shorthands.
struct RunArgs {
  CLI::App* command = nullptr;
  swarm::launcher::RunOptions opt;
  std::string scenario;
  std::optional<int> robots;
  std::optional<long long> steps;
  std::optional<long long> seed;
  std::optional<std::string> mode;
  std::string out;
  CLI::Option* out_option = nullptr;
  std::string security = "auto";
  std::string hosts_file;
  bool allow_missing = false;
  bool slurm = false;
};

void add_run_command(CLI::App& app, RunArgs& a) {
  auto* run = a.command = app.add_subcommand("run", "run one swarm: a world, a monitor and one process per robot");
  run->add_option("scenario", a.scenario, "scenario YAML file (defaults when absent)");
  run->add_option("--robots", a.robots, "number of robots");
  run->add_option("--steps", a.steps, "number of steps");
  run->add_option("--seed", a.seed, "random seed");
  run->add_option("--mode", a.mode, "lockstep or realtime");
  run->add_option("--set", a.opt.overrides, "set a scenario key: key=value (value read as YAML); repeatable");
  a.out_option = run->add_option("--out", a.out, "run folder (default runs/<time>-<pid>)");
  run->add_flag("--force", a.opt.force, "with --out: overwrite a finished run's folder");
  run->add_option("--lease", a.opt.lease_s,
                  "agents' participant lease in seconds: how soon a dead agent is noticed (default 1, or robots/200 above 200)")
      ->check(swarm::cli::in_range(0.01, 600));
  run->add_option("--shard-size", a.opt.shard_size, "agents per DDS domain (discovery cost grows with its square); default 32, more above 1,024 robots")
      ->check(swarm::cli::in_range(1, 5000));
  run->add_option("--realtime-delivery", a.opt.realtime_delivery,
                  "realtime radio: at-decision (deliveries handed over just before the receiver decides) or immediate")
      ->check(CLI::IsMember({"immediate", "at-decision"}));
  run->add_option("--agent-nice", a.opt.agent_nice, "scheduling niceness of agents relative to the world")
      ->check(swarm::cli::in_range(-20, 19));
  run->add_option("--agent-spawn", a.opt.agent_spawn,
                  "how agents start: fork (a fork server loaded once forks each robot_agent), exec (one exec per "
                  "agent), or auto (default: fork for robot_agent, exec for any other agent_command)")
      ->check(CLI::IsMember({"auto", "fork", "exec"}));
  run->add_option("--monitor-nice", a.opt.monitor_nice, "scheduling niceness of the monitor relative to the world")
      ->check(swarm::cli::in_range(-20, 19));
  run->add_flag("--quiet", a.opt.quiet, "no progress line, and no summary when the run completes (failures are still told)");
  run->add_option("--cpu-latency", a.opt.cpu_latency,
                  "auto: idle cores poll instead of sleeping while the run runs (/dev/cpu_dma_latency, root); off")
      ->check(CLI::IsMember({"auto", "off"}));
  run->add_option("--security", a.security,
                  "DDS Security (authenticated, access-controlled, signed and encrypted traffic; RUN_DIR/security): "
                  "on, off, or auto (default: on with --distributed, off on one host)")
      ->check(CLI::IsMember({"on", "off", "auto"}));
  run->add_flag("--distributed", a.opt.distributed,
                "spread the run over hosts: world and monitor here, the agents on others (swarm agents)");
  run->add_option("--host", a.opt.host, "with --distributed: this host's IPv4 address, the one the other hosts reach");
  run->add_option("--local-ids", a.opt.local_ids, "with --distributed: ids of the agents run here too, e.g. 0-9,12 (default none)");
  run->add_option("--startup-timeout", a.opt.startup_timeout_s,
                  "seconds the world waits for every agent (default 60 + 0.1 N, distributed 600)")
      ->check(swarm::cli::in_range(0.1, 86400));
  run->add_option("--hosts", a.hosts_file, "HOSTS.yaml: spread the run over these hosts over SSH (world here)");
  run->add_flag("--allow-missing", a.allow_missing, "with --hosts: a host that cannot be reached loses its robots at step 0");
  run->add_flag("--slurm", a.slurm,
                "inside a Slurm allocation (sbatch, salloc): world and monitor on its first node, the robots over all its "
                "nodes, one swarm agents step (srun) per node");
}

/// `swarm run`, its arguments parsed: one host, several over SSH, or a Slurm allocation.
int run_command(RunArgs& a) {
  swarm::launcher::RunOptions& opt = a.opt;
  if (!a.scenario.empty()) opt.scenario = a.scenario;
  // The named options are --set shorthands, applied before the explicit ones.
  std::vector<std::string> named;
  if (a.robots) named.push_back("robots=" + std::to_string(*a.robots));
  if (a.steps) named.push_back("steps=" + std::to_string(*a.steps));
  if (a.seed) named.push_back("seed=" + std::to_string(*a.seed));
  if (a.mode) named.push_back("mode=" + *a.mode);
  opt.overrides.insert(opt.overrides.begin(), named.begin(), named.end());
  // Given, even empty: an empty --out is refused (run_setup.cpp), never taken for the default.
  if (a.out_option->count() > 0) opt.out = a.out;
  if (a.security != "auto") opt.security = a.security == "on";
  if (a.allow_missing && a.hosts_file.empty()) return std::cerr << "swarm: --allow-missing: only with --hosts\n", 2;
  if (a.slurm && !a.hosts_file.empty()) return std::cerr << "swarm: --slurm: not with --hosts (the allocation says where everything runs)\n", 2;
  if (a.slurm) return swarm::placement::run_with_slurm(opt);
  if (!a.hosts_file.empty()) return swarm::placement::run_with_hosts(opt, a.hosts_file, a.allow_missing);
  return swarm::launcher::run(opt);
}

int swarm_main(int argc, char** argv) {
  CLI::App app{"swarm: a DDS-based multi-process swarm emulator", "swarm"};
  app.require_subcommand(1);
  app.footer("Run `swarm COMMAND --help` for a command's options. Exit codes: 0 done, 1 a process or the command\n"
             "failed, 2 bad input (one line says what; nothing started), 130 interrupted.");
  swarm::cli::add_version(app, "swarm");
  RunArgs run_args;
  add_run_command(app, run_args);
  auto* agents = app.add_subcommand("agents", "run a slice of a distributed run's agents on this host");
  swarm::launcher::AgentsOptions agents_opt;
  agents->add_option("run_dir", agents_opt.run_dir, "the run folder of `swarm run --distributed` (or a copy of it)")
      ->required();
  agents->add_option("--ids", agents_opt.ids, "robot ids to run here: ids and ranges, e.g. 0-49 or 0-9,12,20-29")
      ->required();
  agents->add_option("--host", agents_opt.host, "this host's IPv4 address (default: the one on the route to the world)");
  agents->add_option("--world", agents_opt.world, "the world's address (default: the one in distributed.json)");
  agents->add_option("--agent-nice", agents_opt.agent_nice, "scheduling niceness of the agents")
      ->check(swarm::cli::in_range(-20, 19));
  agents->add_option("--agent-spawn", agents_opt.agent_spawn, "how agents start: fork, exec or auto (as swarm run's)")
      ->check(CLI::IsMember({"auto", "fork", "exec"}));
  bool stop_on_eof = false;
  agents->add_flag("--stop-on-stdin-eof", stop_on_eof, "stop when stdin closes (an SSH session of swarm run --hosts)");
  auto* evolve = app.add_subcommand("evolve", "the genetic algorithm of evolution-beta: swarm runs per genome, generations.csv");
  swarm::evolve::Options evo;
  evolve->add_option("config", evo.config, "EVOLVE.yaml")->required();
  evolve->add_option("--out", evo.out, "evolution folder (default runs/evolve-<time>-<pid>)");
  evolve->add_option("--jobs", evo.jobs, "swarm runs at once (overrides the file's jobs)")->check(swarm::cli::in_range(1, 256));
  evolve->add_option("--engine", evo.engine,
                     "processes (every run a real swarm run; the file's default) or inprocess (swarm_floor: the same "
                     "cores in one process, the same records)");
  evolve->add_flag("--resume", evo.resume, "continue after the folder's last complete generation");
  swarm::sweep::Options sweep_opt;
  auto* sweep = swarm::sweep::add_command(app, sweep_opt);
  auto* fault = app.add_subcommand("fault", "inject one fault into a running run, e.g. swarm fault RUN loss p=0.2 duration=1000");
  std::string fault_run;
  std::vector<std::string> fault_words;
  double fault_timeout = 10.0;
  fault->add_option("run_dir", fault_run, "the run folder of a running run")->required();
  fault->add_option("fault", fault_words,
                    "KIND key=value ... (values read as YAML; at=STEP, default the next step), or one YAML flow map")
      ->required();
  fault->add_option("--timeout", fault_timeout, "seconds to wait for the world's answer")->check(swarm::cli::in_range(0.1, 3600));
  auto* keys = app.add_subcommand("keys", "every scenario key: type, default, bounds or choices, what it does");
  bool keys_as_json = false;
  keys->add_flag("--json", keys_as_json, "as JSON, for tools: [{name, type, default, lo, hi, choices, doc}, ...]");
  // Tools that live beside the launcher: it hands the command line over to them.
  // Their own --help shows their options: it is handed over too.
  auto* watch = app.add_subcommand("watch", "follow a running run: its latest measures on one refreshing line");
  watch->allow_extras();
  watch->prefix_command();
  watch->set_help_flag();
  auto* view = app.add_subcommand("view", "watch runs in a browser: live while they run, replayed after (swarm view [RUN_DIR ...] [--port P])");
  view->allow_extras();
  view->prefix_command();
  view->set_help_flag();  // --help is the viewer's own
  auto* report = app.add_subcommand("report", "plots, snapshots and index.html for one or several run folders");
  report->allow_extras();
  report->prefix_command();
  auto* exporter = app.add_subcommand("export", "a run folder as an MCAP file for Foxglove: swarm export RUN_DIR --mcap FILE");
  exporter->allow_extras();
  exporter->prefix_command();
  exporter->set_help_flag();  // --help is the exporter's own
  report->set_help_flag();
  if (argc <= 1) {
    // `swarm` alone: a usage error (CLI11: a required subcommand is missing), answered with the list of commands.
    std::cerr << app.help();
    return swarm::exit_code::kBadInput;
  }
  // A misspelt command: one line with the nearest one (CLI11 would say "A subcommand is required").
  if (const std::string first = argv[1]; !first.empty() && first[0] != '-') {
    std::vector<std::string> names;
    for (const auto* c : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(c->get_name());
    if (std::find(names.begin(), names.end(), first) == names.end()) {
      std::cerr << "swarm: '" << first << "' is not a command" << swarm::suggest::did_you_mean(first, names)
                << " (see swarm --help)\n";
      return swarm::exit_code::kBadInput;
    }
  }
  if (const auto rc = swarm::cli::parse(app, argc, argv, "swarm")) return *rc;  // bad arguments: one line, 2
  if (*watch || *report || *exporter || *view) {
    const std::string dir = swarm::launcher::tool_dir();
    std::vector<std::string> args;
    if (*watch) args = {dir + "/swarm_watch"};
    else if (*view) args = {dir + "/swarm_view"};
    else if (*exporter) args = {swarm::launcher::node_exe(), dir + "/swarm_export.js"};
    else args = {"/usr/bin/python3", dir + "/swarm_report.py"};
    for (const auto& a : (*watch ? watch : *view ? view : *exporter ? exporter : report)->remaining()) args.push_back(a);
    std::vector<char*> cargs;
    for (auto& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    execv(cargs[0], cargs.data());
    std::cerr << "swarm: cannot run " << args[0] << "\n";
    return swarm::exit_code::kFailed;
  }
  if (*keys) return std::cout << (keys_as_json ? swarm::scenario::keys_json() : swarm::scenario::keys_text()), 0;
  if (*agents) {
    if (stop_on_eof) swarm::placement::stop_on_stdin_eof();
    agents_opt.bin_dir = swarm::launcher::tool_dir();
    return swarm::launcher::agents(agents_opt);
  }
  if (*sweep) {
    sweep_opt.swarm_exe = swarm::launcher::tool_dir() + "/swarm";
    return swarm::sweep::sweep(sweep_opt);
  }
  if (*fault) return swarm::launcher::fault_command(fault_run, fault_words, fault_timeout);
  if (*evolve) {
    evo.swarm_exe = swarm::launcher::tool_dir() + "/swarm";
    return swarm::evolve::evolve(evo);
  }
  if (*run_args.command) return run_command(run_args);
  return swarm::exit_code::kBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  // Whatever escapes a command is one line and exit 1, never an abort.
  try {
    return swarm_main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "swarm: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "swarm: an unexpected error\n";
  }
  return swarm::exit_code::kFailed;
}
