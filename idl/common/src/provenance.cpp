#include "common/provenance.hpp"

#include <unistd.h>

#include <ctime>
#include <fstream>
#include <iterator>

#include "common/build_info.hpp"

namespace swarm::provenance {
namespace {

// Taken during static initialisation, before main: when the program started.
const std::chrono::system_clock::time_point kStarted = std::chrono::system_clock::now();

}  // namespace

const char* version() { return kBuildVersion; }
const char* commit() { return kBuildCommit; }

std::string version_line(const std::string& program) {
  return program + " " + version() + " (commit " + commit() + ")";
}

std::string iso8601_utc(std::chrono::system_clock::time_point t) {
  const std::time_t s = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::vector<std::string> split_cmdline(const std::string& bytes) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : bytes) {
    if (c == '\0') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) out.push_back(cur);  // a last argument without its NUL
  return out;
}

std::vector<std::string> command() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return split_cmdline(bytes);
}

std::string started_at() { return iso8601_utc(kStarted); }

std::string host() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

void stamp(nlohmann::json& summary) {
  auto put = [&](const char* key, nlohmann::json v) {
    if (!summary.contains(key)) summary[key] = std::move(v);
  };
  put("version", version());
  put("commit", commit());
  put("command", command());
  put("started_at", started_at());
  put("host", host());
}

}  // namespace swarm::provenance
