#include "launcher/export_mcap.hpp"

#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <sstream>

#include "process/children.hpp"
#include "launcher/run.hpp"

namespace swarm::launcher {

std::string node_exe() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/node";
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "/usr/bin/node";
}

int export_mcap(const std::string& run_dir, const std::string& mcap_file, const std::string& log, std::string& why) {
  process::Children kids;
  pid_t pid = 0;
  try {
    pid = kids.spawn({node_exe(), tool_dir() + "/swarm_export.js", run_dir, "--mcap", mcap_file},
                     {"SWARM_EXPORT_QUIET=1"}, log);
  } catch (const std::exception& e) {
    why = std::string("record_mcap: cannot start the exporter: ") + e.what();
    return 1;
  }
  // An export reads the whole record; a million-row run takes a while, so no deadline.
  for (;;) {
    for (const auto& e : kids.wait_for({pid}, 3600.0)) {
      if (e.pid != pid) continue;
      if (e.code != 0) why = "record_mcap: the exporter exited " + std::to_string(e.code) + " (see " + log + ")";
      return e.code;
    }
  }
}

int record_mcap(const std::string& run_dir, int code) {
  std::string why;
  if (export_mcap(run_dir, run_dir + "/run.mcap", run_dir + "/logs/export.log", why) == 0) return code;
  std::cerr << "swarm: " << why << "\n";
  return code == 0 ? 1 : code;
}

}  // namespace swarm::launcher
