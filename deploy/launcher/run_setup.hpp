// What `swarm run` sets up before it starts a child: the agents run here, the
// run folder (held by this launcher), the run's DDS domains, Cyclone files and
// PKI, the run's id, and the host's CPU wake-up latency.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "common/run_folder.hpp"
#include "common/text_file.hpp"
#include "launcher/cyclone_config.hpp"
#include "launcher/run.hpp"
#include "scenario/scenario.hpp"

namespace swarm::launcher {

namespace fs = std::filesystem;

/// Seconds since the epoch, now.
double epoch_now();
/// Writes `text` to `p` whole or not at all (common/text_file.hpp).
using text_file::write_atomic;
/// True when the file system holding `dir` has (almost) no space left.
bool file_system_full(const fs::path& dir);
/// 128 random bits in hex: the run's id (SWARM_RUN_ID).
std::string new_run_id();
/// Writes the run's id and secret (common/vouch.hpp) to `p`, two lines, readable
/// by its owner only (0600; a file or symlink already there is removed first,
/// the new one is made with O_EXCL and O_NOFOLLOW). Throws std::runtime_error.
void write_run_key(const fs::path& p, const std::string& run_id, const std::string& secret);

/// What a run folder holds that --out must not overwrite without --force:
/// "a finished run (...)", "an incomplete run (...)" (records without a whole
/// summary.json: a launcher killed, a full disk), or empty when nothing.
std::string run_folder_state(const fs::path& dir);

/// The agents this host runs: all of them, or in a distributed run the
/// --local-ids slice. Throws InputError (agents.hpp) naming the option.
std::vector<int> local_ids_of(const RunOptions& opt, int robots);

/// The run folder, prepared and held: created, locked by this launcher
/// (DIR/launcher.lock, an exclusive flock naming the holder's PID, kept until
/// this object dies; no child inherits it), a finished run refused unless
/// --force, logs/ and dds/ made, scenario.yaml written, the previous run's
/// files that would mislead removed. Throws InputError.
class RunDir {
 public:
  RunDir(const RunOptions& opt, const scenario::Scenario& s);
  ~RunDir();
  RunDir(const RunDir&) = delete;
  RunDir& operator=(const RunDir&) = delete;
  const fs::path& path() const { return dir_; }

 private:
  fs::path dir_;
  int fd_ = -1;
};

/// The run's DDS: its domains (held until this object dies), the Cyclone
/// configuration of every role in DIR/dds, and with DDS Security the run's own
/// CA and identities (launcher/security.hpp).
class RunDds {
 public:
  /// Throws std::runtime_error (a PKI that cannot be made, no free domain).
  RunDds(const RunOptions& opt, const scenario::Scenario& s, const fs::path& dir);
  ~RunDds();
  RunDds(const RunDds&) = delete;
  RunDds& operator=(const RunDds&) = delete;

  const DdsLayout& layout() const { return layout_; }
  int shard_size() const { return shard_size_; }
  bool secure() const { return secure_; }
  /// The launcher's own configuration (XML text), for process orders.
  const std::string& launcher_xml() const { return launcher_xml_; }

 private:
  DdsLayout layout_;
  int shard_size_ = 0;
  bool secure_ = false;
  std::string launcher_xml_;
  std::vector<int> domain_locks_;
};

/// A distributed run: writes DIR/dds/distributed.json and tells the user what to run on the other hosts.
void announce_distributed(const RunOptions& opt, const scenario::Scenario& s, const fs::path& dir, const RunDds& dds,
                          const std::vector<int>& local_ids, double lease_s, const std::string& run_id);

/// While it lives, asks the kernel to keep every CPU's wake-up latency at zero
/// (the PM QoS interface /dev/cpu_dma_latency): idle cores poll instead of
/// halting. A lockstep step is a chain of hand-overs between processes; on a
/// virtual machine each wake of a halted core costs tens of microseconds (20
/// robots x 100,000 steps: 7.2 s of stepping with halting cores, 2.9 s
/// without). The cost: idle cores spin while the run runs. Needs write access
/// to the device (root); held() says whether it was granted.
class CpuLatencyHold {
 public:
  explicit CpuLatencyHold(bool want);
  ~CpuLatencyHold();
  CpuLatencyHold(const CpuLatencyHold&) = delete;
  CpuLatencyHold& operator=(const CpuLatencyHold&) = delete;
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

/// Waits (at most `timeout_s`) until the world (process `world`) has made the
/// participant of every shard's domain (RUN_DIR/dds/world_ready), or has ended,
/// so that the first discovery message of a participant made after this
/// reaches a world that listens.
void wait_for_world_ready(const fs::path& run_dir, pid_t world, double timeout_s);

}  // namespace swarm::launcher
