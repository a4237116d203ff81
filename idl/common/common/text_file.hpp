// Whole text files: read one, write one atomically. One error behaviour: a
// file that cannot be read or written is a std::runtime_error naming it
// ("cannot read PATH"); a caller for whom a missing file is an answer asks
// read_text_if.
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace swarm::text_file {

/// The file's bytes, or nothing when it cannot be opened (absent, unreadable).
inline std::optional<std::string> read_text_if(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The file's bytes; throws std::runtime_error("cannot read PATH") when it cannot be opened.
inline std::string read_text(const std::filesystem::path& p) {
  auto text = read_text_if(p);
  if (!text) throw std::runtime_error("cannot read " + p.string());
  return std::move(*text);
}

/// Writes PATH.tmp, then renames it over PATH: a reader sees the old file or
/// the new one, never half of it. Throws std::runtime_error("cannot write PATH.tmp").
inline void write_atomic(const std::filesystem::path& p, const std::string& text) {
  const std::filesystem::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc | std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, p);
}

}  // namespace swarm::text_file
