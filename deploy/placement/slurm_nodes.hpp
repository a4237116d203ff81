// `swarm run --slurm`, its pure part: the allocation's nodes from Slurm's
// compressed host list (SLURM_JOB_NODELIST), and the hosts that place the
// robots on them. No processes, no sockets here.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "launcher/hosts.hpp"

namespace swarm::placement {

struct NodeListError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// "node[1-3,07],gpu01" -> node1 node2 node3 node07 gpu01 (ranges keep their
/// zero padding: "n[08-10]" -> n08 n09 n10; several bracket groups in one
/// name expand as a product). Throws NodeListError naming the list.
std::vector<std::string> expand_nodelist(const std::string& list);

/// The hosts of an allocation: one per node, in the list's order, each given
/// a share of the robots (weight 1), swarm at `swarm_path`, the run's copy in
/// a folder of its own per node and job (`/tmp/swarm-slurm-<job>-<node>`), so
/// that nodes that share /tmp, or the run folder itself, never overwrite each
/// other's copies. `addresses[k]` is node k's IPv4 address.
std::vector<launcher::hosts::Host> slurm_hosts(const std::vector<std::string>& nodes,
                                               const std::vector<std::string>& addresses, const std::string& job,
                                               const std::string& swarm_path);

/// The srun command line that runs `script` (sh) on `node` as a step of `job`:
/// one task on that node, sharing the allocation's CPUs with the other steps
/// (--overlap), its stdin and stdout the launcher's pipes, no srun chatter.
std::vector<std::string> srun_argv(const std::string& job, const std::string& node, const std::string& script);

}  // namespace swarm::placement
