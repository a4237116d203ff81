// `swarm run --hosts HOSTS.yaml`, its pure part: the hosts file, the split of
// the robot ids over the hosts, and the SSH command lines and remote scripts
// the placement edge (deploy/placement/remote.cpp) runs. No processes, no sockets here.
//
// A hosts file:
//
//   ssh_config: lab/ssh_config      # optional: ssh -F FILE (default: the user's own ~/.ssh/config)
//   world:                          # optional: this host, where the world and the monitor run
//     address: 10.0.0.1             # the address the other hosts reach (default: the route to the first host)
//     agents: 4                     # agents run here too (default 0), or weight: W
//   hosts:
//     - name: lab2                  # logs/agents-lab2.log (default: the address)
//       address: 10.0.0.2           # the host's IPv4 address for DDS (required)
//       ssh: lab2.example.org       # SSH destination (default: the address)
//       user: swarm                 # optional (default: ssh's choice)
//       port: 22                    # optional SSH port
//       swarm: /opt/swarm/build/bin/swarm   # swarm there (default: the same path as here)
//       dir: swarm-runs             # where run copies go there (default swarm-runs, under the login's home)
//       agents: 10                  # how many agents, or weight: W (share of what no `agents` takes; default weight 1)
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::launcher::hosts {

/// Bad hosts file: what() is one line naming the file, the key and the value.
struct HostsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Host {
  std::string name;              ///< used in file names; default: the address
  std::string address;           ///< IPv4 address for DDS (`swarm agents --host`)
  std::string ssh;               ///< SSH destination; default: the address
  std::string user;              ///< SSH login; empty: ssh's choice
  int port = 0;                  ///< SSH port; 0: ssh's choice
  std::string swarm;             ///< path of the swarm launcher there
  std::string dir = "swarm-runs";  ///< folder of the run copies there (relative: under the login's home)
  std::optional<int> agents;     ///< a fixed number of agents
  std::optional<double> weight;  ///< a share of the agents no fixed count takes
};

struct HostsFile {
  std::string path;
  std::string ssh_config;        ///< ssh -F; empty: the user's own
  std::string world_address;     ///< empty: this host's address on the route to the first host
  std::optional<int> world_agents;
  std::optional<double> world_weight;
  std::vector<Host> hosts;
};

/// Parses the text of a hosts file (`path` names it in errors; a relative
/// ssh_config is taken relative to the file's folder). `default_swarm` is the
/// swarm path of hosts that do not give one. Throws HostsError.
HostsFile parse_hosts(const std::string& text, const std::string& path, const std::string& default_swarm);
/// Reads and parses `path`. Throws HostsError (a missing file too).
HostsFile load_hosts(const std::string& path, const std::string& default_swarm);

/// Which robot ids run where: contiguous ranges, the world's host first, then
/// the hosts in file order.
struct Split {
  std::vector<int> world_ids;
  std::vector<std::vector<int>> host_ids;  ///< one per HostsFile::hosts entry
};

/// Fixed counts first; what is left goes to the weighted hosts in proportion
/// (largest remainder, ties to the earlier host). A remote host with neither
/// `agents` nor `weight` has weight 1; the world's host has weight 0 unless it
/// says otherwise. Throws HostsError when the counts exceed `robots` or leave
/// robots nobody takes.
Split split_ids(const HostsFile& f, int robots);

/// `s` as one word for a POSIX shell ('...' with ' escaped).
std::string shell_quote(const std::string& s);

/// The ssh command line that runs `remote_command` on `h`: no password prompt
/// (BatchMode), a short connection timeout, no terminal, keep-alives.
std::vector<std::string> ssh_argv(const HostsFile& f, const Host& h, const std::string& remote_command);

/// How the build is compared: by `swarm --version` output when the local one
/// has the flag, else by the SHA-256 of swarm and robot_agent.
enum class BuildCheck { kVersion, kChecksum };

/// The first part of a host's SSH session: prints "ready", waits for one line
/// on stdin, prints "clock <epoch seconds>", then the build's identity
/// ("version: ..." lines and "version-rc N", and "sum: HASH PATH" lines), sends
/// the UDP probe `token` to world:port ("probe-sent", or "probe-nobash" without
/// bash there) and prints "checked".
std::string check_script(const Host& h, const std::string& world, int probe_port, const std::string& token);

/// What a check session printed.
struct CheckOutput {
  bool ready = false;
  std::optional<double> clock;      ///< the remote epoch time
  bool no_binary = false;           ///< no executable at the swarm path
  std::string version;              ///< the remote `swarm --version` lines
  int version_rc = -1;
  std::vector<std::string> sums;    ///< SHA-256 of swarm, robot_agent (in that order)
  bool probe_sent = false;
  bool probe_nobash = false;
};
CheckOutput parse_check_output(const std::string& out);

/// The first hash of each line of `sha256sum` output.
std::vector<std::string> parse_sums(const std::string& out);

/// Empty when the remote build equals the local one; else why not (one phrase).
std::string compare_build(BuildCheck how, const std::string& local_version, const std::vector<std::string>& local_sums,
                          const CheckOutput& remote);

/// Where the run's copy goes on `h`: h.dir + "/" + the run folder's last name.
std::string remote_run_dir(const Host& h, const std::string& local_run_dir);

/// The files of the run folder a host with robots `ids` needs, relative to the
/// folder: scenario.yaml, dds/distributed.json, dds/secret and, when the run is secured, the
/// CA certificate, the governance, the launcher's identity and robot-<i>'s only.
std::vector<std::string> files_for(const std::vector<int>& ids, bool secured);

/// The second part of the session: waits for a line "go N" (anything else, or
/// the end of stdin: exit 0), unpacks the N bytes of a tar archive that follow
/// on stdin into the run's copy (the old copy's files removed first), prints
/// "copied", runs `swarm agents` there (it stops when stdin closes), then
/// prints `marker` and the agents' log, and exits with swarm agents' code.
std::string agents_script(const Host& h, const std::string& remote_dir, const std::vector<int>& ids,
                          const std::string& world, const std::string& marker);

/// The remote command that runs `script` with sh, whatever the login's shell is.
std::string remote_sh(const std::string& script);

/// The clock offset of a host (remote - local, seconds) from a request sent at
/// local time t0, answered with remote time `remote`, received at t1; `error`
/// is the half round trip.
struct Offset {
  double offset = 0.0;
  double error = 0.0;
};
Offset clock_offset(double t0, double remote, double t1);

/// The last non-empty line of `text` ("" when none), without a trailing '\r'.
std::string last_line(const std::string& text);

}  // namespace swarm::launcher::hosts
