// swarm export and `record_mcap: true`: the run folder as an MCAP file, written
// by the Node.js exporter deploy/export/swarm_export.js (beside the executables
// as swarm_export.js).
#pragma once

#include <string>

namespace swarm::launcher {

/// The Node.js interpreter: the first `node` on PATH, else /usr/bin/node.
std::string node_exe();

/// Runs the exporter on `run_dir`, writing `mcap_file`, its output appended to
/// `log`, and waits for it. Returns its exit code (0: written); on failure
/// `why` says what happened in one line.
int export_mcap(const std::string& run_dir, const std::string& mcap_file, const std::string& log, std::string& why);

/// `record_mcap: true`: after the run, RUN_DIR/run.mcap (exporter output in
/// RUN_DIR/logs/export.log). Returns the run's exit code `code`, or 1 when the
/// run had succeeded and the export failed (one line on stderr says why).
int record_mcap(const std::string& run_dir, int code);

}  // namespace swarm::launcher
