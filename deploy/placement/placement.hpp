// Where a run's agents go, and how they get there: one interface, three back
// ends. A run spread over hosts (remote.cpp) does the same for every back end:
// it splits the robots over the hosts (hosts::split_ids), checks each host
// (same build, UDP reaches the world, clock offset), starts the world here,
// copies each host what its agents need and starts `swarm agents` there, stops
// them (their session's stdin closes) and fetches their logs. A Placement says
// only how a shell script reaches a host, as one session whose stdin and
// stdout are the launcher's pipes:
//   Ssh    `ssh HOST sh -c SCRIPT` (swarm run --hosts HOSTS.yaml)
//   Slurm  `srun --jobid J --nodelist NODE --overlap sh -c SCRIPT`, one step per
//          node of the allocation (swarm run --slurm)
//   Local  `sh -c SCRIPT` on this host (a host of a hosts file whose ssh is `local`)
// A run on one host without any of these is run.cpp's (its AgentFleet).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "launcher/hosts.hpp"
#include "launcher/run.hpp"

namespace swarm::placement {

using launcher::hosts::Host;

class Placement {
 public:
  virtual ~Placement() = default;
  /// "SSH", "srun", "sh": how the sessions are named in messages and logs.
  virtual std::string session_name() const = 0;
  /// The command line that runs `script` with sh on `h`.
  virtual std::vector<std::string> session(const Host& h, const std::string& script) const = 0;
  /// Why a session that exited with `code` and stderr `err` failed, in one phrase.
  virtual std::string reason(int code, const std::string& err) const = 0;
  /// "host lab2 (swarm@lab2.example.org port 2222)", "node node2": a host in messages.
  virtual std::string describe(const Host& h) const = 0;
};

/// Over SSH with the hosts file's ssh_config (BatchMode, keep-alives); a host whose
/// `ssh` is "local" runs its script here with sh.
std::unique_ptr<Placement> ssh_placement(const launcher::hosts::HostsFile& file);
/// Steps of the Slurm job `job` (srun).
std::unique_ptr<Placement> slurm_placement(const std::string& job);
/// sh on this host.
std::unique_ptr<Placement> local_placement();

/// What a spread run places: the hosts, the world's address, and the split.
struct Plan {
  std::string source;         ///< the hosts file, or "the Slurm allocation": names the plan in messages and hosts.json
  std::string world;          ///< the world's (this host's) address the others reach
  launcher::hosts::Split split;
  std::vector<Host> hosts;    ///< one per split.host_ids entry
};

/// The run over `plan`, its hosts reached through `placement`: the exit code of
/// the run (0, 1, 130), 1 when a host cannot be reached or fails to start (unless
/// allow_missing: its robots are lost at step 0), 2 on bad input (another build there).
int run_placed(const launcher::RunOptions& opt, const Plan& plan, const Placement& placement, bool allow_missing);

/// `swarm run` with `--hosts`: the hosts file read and split, then run_placed over SSH.
int run_with_hosts(const launcher::RunOptions& opt, const std::string& hosts_file, bool allow_missing);

/// `swarm run --slurm` inside an allocation: the world and the monitor here (the
/// first node of SLURM_JOB_NODELIST), the robots split over every node of the
/// allocation, one `swarm agents` step (srun) per node. 2 when not inside an
/// allocation or not on its first node.
int run_with_slurm(const launcher::RunOptions& opt);

/// For `swarm agents --stop-on-stdin-eof` (what a session runs): a SIGTERM to
/// this process once its stdin closes, i.e. when the session ends, however it ends.
void stop_on_stdin_eof();

}  // namespace swarm::placement
