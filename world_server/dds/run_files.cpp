#include "world_server/dds/run_files.hpp"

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
  // A full disk leaves the last whole line, never an empty file under the name.
  run_folder::write_progress(dir_, {step, steps, alive});
}

void write_world_ready(const std::string& run_dir) {
  if (run_dir.empty()) return;
  std::ofstream(run_folder::path(run_dir, run_folder::File::kWorldReady));
}

}  // namespace swarm::world
