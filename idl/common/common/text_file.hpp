// Whole text files: read one, write one atomically. One error behaviour: a
// file that cannot be read or written is a std::runtime_error naming it
// ("cannot read PATH", "cannot write PATH: no space left on device"); a
// caller for whom a missing file is an answer asks read_text_if.
#pragma once

#include <cctype>
#include <cerrno>
#include <cstring>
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

/// A failed write's errno as words: "no space left on device" for a full disk
/// or quota, else strerror's text with a small first letter.
inline std::string error_text(int err) {
  if (err == ENOSPC || err == EDQUOT) return "no space left on device";
  if (err == 0) return "a write failed";
  std::string t = std::strerror(err);
  if (!t.empty()) t[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(t[0])));
  return t;
}

/// Writes PATH.tmp, then renames it over PATH: a reader sees the old file or
/// the new one, never half of it, and a failed write leaves nothing beside.
/// Throws std::runtime_error("cannot write PATH: REASON"), REASON from
/// error_text() ("no space left on device" on a full disk).
inline void write_atomic(const std::filesystem::path& p, const std::string& text) {
  const std::filesystem::path tmp = p.string() + ".tmp";
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::trunc | std::ios::binary);
    out << text;
    out.flush();
    if (out) out.close();
    if (!out) {
      const int err = errno;  // the failed open's or write's (ENOSPC on a full disk)
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("cannot write " + p.string() + ": " + error_text(err));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, p, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + p.string() + ": " + ec.message());
  }
}

}  // namespace swarm::text_file
