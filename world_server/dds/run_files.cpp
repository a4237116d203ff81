#include "world_server/dds/run_files.hpp"

#include <cstdio>
#include <ctime>
#include <fstream>

namespace swarm::world {

double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) / 1e9;
}

double epoch_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void Progress::maybe_write(std::int64_t step, std::int64_t steps, int alive, bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  const std::string tmp = path_ + ".tmp";
  bool ok = false;
  {
    std::ofstream out(tmp);
    out << step << ' ' << steps << ' ' << alive << '\n';
    out.close();
    ok = static_cast<bool>(out);
  }
  // A full disk leaves the last whole line, never an empty file under the name.
  if (!ok || std::rename(tmp.c_str(), path_.c_str()) != 0) std::remove(tmp.c_str());
}

void write_world_ready(const std::string& run_dir) {
  if (run_dir.empty()) return;
  std::ofstream(run_dir + "/dds/world_ready");
}

void write_world_stats(const std::string& run_dir, const WorldStats& st) {
  // Whole or absent (the launcher reads it into summary.json): written beside, then renamed.
  const std::string path = run_dir + "/world_stats.json", tmp = path + ".tmp";
  std::ofstream out(tmp, std::ios::trunc);
  out << "{\"steps\": " << st.steps << ", \"stepping_wall_s\": " << st.wall_s << ", \"stepping_cpu_s\": " << st.cpu_s
      << ", \"cpu_share\": " << (st.wall_s > 0 ? st.cpu_s / st.wall_s : 0.0) << ", \"agent_wakes\": " << st.agent_wakes
      << ", \"rejected_messages\": {";
  const char* sep = "";
  for (const auto& [topic, count] : st.rejected) {
    out << sep << '"' << topic << "\": " << count;
    sep = ", ";
  }
  out << "}, \"seed_determined\": " << (st.seed_determined ? "true" : "false") << ", \"startup_s\": " << st.startup_s
      << ", \"agents_joined\": " << st.agents_joined;
  if (!st.startup_failure.empty()) {
    out << ", \"startup_failure\": \"";
    for (const char c : st.startup_failure) {
      if (c == '"' || c == '\\') out << '\\' << c;
      else if (static_cast<unsigned char>(c) >= 0x20) out << c;
    }
    out << '"';
  }
  out << "}\n";
  out.close();
  if (!out || std::rename(tmp.c_str(), path.c_str()) != 0) std::remove(tmp.c_str());
}

}  // namespace swarm::world
