// Provenance of a record: which build made it, from which command line, when
// and where. summary.json carries these keys (README "The run folder").
#pragma once

#include <nlohmann/json.hpp>

#include <chrono>
#include <string>
#include <vector>

namespace swarm::provenance {

/// The project version (CMake's project(VERSION)), baked in at configure time.
const char* version();
/// `git rev-parse --short HEAD` of the source tree at configure time; "unknown"
/// outside a git tree or without git.
const char* commit();
/// "<program> <version> (commit <commit>)": the --version line of a binary.
std::string version_line(const std::string& program);

/// A UTC time as ISO 8601 with whole seconds: 2026-12-15T15:25:03Z.
std::string iso8601_utc(std::chrono::system_clock::time_point t);
/// argv from the bytes of /proc/<pid>/cmdline (arguments separated and ended by NUL).
std::vector<std::string> split_cmdline(const std::string& bytes);

/// This process: its argv (from /proc/self/cmdline), the time it started (UTC,
/// taken when the program was loaded) and the host's name.
std::vector<std::string> command();
std::string started_at();
std::string host();

/// Adds version, commit, command, started_at and host to a summary object.
/// Keys already there are left alone (a distributed run's `host` is the
/// address the world is bound to).
void stamp(nlohmann::json& summary);

}  // namespace swarm::provenance
