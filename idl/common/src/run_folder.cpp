#include "common/run_folder.hpp"

#include <fstream>
#include <stdexcept>

#include "common/text_file.hpp"

namespace swarm::run_folder {

const std::vector<Entry>& entries() {
  static const std::vector<Entry> all = {
#define SWARM_RUN_FILE_ENTRY(id, name, writer, readers) {File::id, name, writer, readers},
      SWARM_RUN_FILES(SWARM_RUN_FILE_ENTRY)
#undef SWARM_RUN_FILE_ENTRY
  };
  return all;
}

std::string_view name(File f) { return entries().at(static_cast<std::size_t>(f)).name; }

fs::path path(const fs::path& dir, File f) { return dir / std::string(name(f)); }

fs::path agent_xml(const fs::path& dir, int shard) {
  const fs::path first = path(dir, File::kAgentXml);
  return shard == 0 ? first : first.parent_path() / ("agent-" + std::to_string(shard) + ".xml");
}

bool replace_file(const fs::path& p, const std::string& text) {
  try {
    text_file::write_atomic(p, text);
    return true;
  } catch (const std::runtime_error&) {
    return false;
  }
}

namespace {

std::optional<nlohmann::json> read_object(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  return j;
}

}  // namespace

void write_summary(const fs::path& dir, const nlohmann::json& j) {
  text_file::write_atomic(path(dir, File::kSummary), j.dump(2) + "\n");
}

std::optional<nlohmann::json> read_summary(const fs::path& dir) {
  return read_object(path(dir, File::kSummary));
}

bool finished(const nlohmann::json& summary) {
  return summary.is_object() && summary.contains("status") && summary["status"].is_string();
}

std::string progress_text(const Progress& p) {
  return std::to_string(p.step) + ' ' + std::to_string(p.steps) + ' ' + std::to_string(p.alive) +
         '\n';
}

bool write_progress(const fs::path& dir, const Progress& p) {
  return replace_file(path(dir, File::kProgress), progress_text(p));
}

std::optional<Progress> read_progress(const fs::path& dir) {
  std::ifstream in(path(dir, File::kProgress));
  Progress p;
  if (in >> p.step >> p.steps >> p.alive) return p;
  return std::nullopt;
}

nlohmann::json to_json(const WorldStats& w) {
  nlohmann::json j = {{"steps", w.steps},
                      {"stepping_wall_s", w.wall_s},
                      {"stepping_cpu_s", w.cpu_s},
                      {"cpu_share", w.wall_s > 0 ? w.cpu_s / w.wall_s : 0.0},
                      {"agent_wakes", w.agent_wakes},
                      {"rejected_messages", w.rejected},
                      {"seed_determined", w.seed_determined},
                      {"startup_s", w.startup_s},
                      {"agents_joined", w.agents_joined}};
  if (!w.startup_failure.empty()) j["startup_failure"] = w.startup_failure;
  return j;
}

bool write_world_stats(const fs::path& dir, const WorldStats& w) {
  // Invalid UTF-8 in a failure line (a host name, say) is replaced, not thrown.
  return replace_file(
      path(dir, File::kWorldStats),
      to_json(w).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

std::optional<WorldStats> read_world_stats(const fs::path& dir) {
  const auto j = read_object(path(dir, File::kWorldStats));
  if (!j) return std::nullopt;
  WorldStats w;
  try {
    w.steps = j->value("steps", std::int64_t{0});
    w.wall_s = j->value("stepping_wall_s", 0.0);
    w.cpu_s = j->value("stepping_cpu_s", 0.0);
    w.agent_wakes = j->value("agent_wakes", std::uint64_t{0});
    w.rejected = j->value("rejected_messages", std::map<std::string, std::uint64_t>{});
    w.seed_determined = j->value("seed_determined", false);
    w.startup_s = j->value("startup_s", 0.0);
    w.agents_joined = j->value("agents_joined", 0);
    w.startup_failure = j->value("startup_failure", std::string());
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;  // a key of the wrong type: not the world's file
  }
  return w;
}

}  // namespace swarm::run_folder
