// What swarm view's API says about the machine's files: run folders by their
// relative names only, never an absolute path of this machine. A folder given
// as a plain relative path is shown as given; an absolute one, or one that
// climbs out with "..", by its name. Text from the record (an event's detail,
// an error) has the run's folder replaced by that name and any other absolute
// path by its last component ("(see /home/u/runs/r/logs/world.log)" becomes
// "(see r/logs/world.log)", "/usr/lib/x/prog said" becomes "prog said").
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace swarm::view {

/// A run folder as the API names it.
inline std::string shown_dir(const std::string& dir) {
  const std::filesystem::path p = std::filesystem::path(dir).lexically_normal();
  bool climbs = false;
  for (const auto& part : p) climbs = climbs || part == "..";
  if (p.is_relative() && !climbs && !p.empty() && p != "." && p != "./") {
    std::string t = p.string();
    while (t.size() > 1 && t.back() == '/') t.pop_back();
    return t;
  }
  const std::filesystem::path whole = std::filesystem::absolute(p).lexically_normal();
  const auto name = whole.has_filename() ? whole.filename() : whole.parent_path().filename();
  return name.empty() ? std::string("run") : name.string();
}

/// The spellings of a run folder that may appear in its record: as given,
/// absolute, and with its links resolved; longest first.
inline std::vector<std::string> dir_spellings(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  auto add = [&](std::string s) {
    while (s.size() > 1 && s.back() == '/') s.pop_back();
    if (!s.empty() && s != "." && std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  };
  add(dir);
  std::error_code ec;
  add(fs::absolute(dir, ec).lexically_normal().string());
  const auto canonical = fs::weakly_canonical(dir, ec);
  if (!ec) add(canonical.string());
  std::sort(out.begin(), out.end(), [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  return out;
}

/// `text` without absolute paths: each spelling of the run folder becomes
/// `name`, any other absolute path (a '/' that starts a word) its last part.
inline std::string without_paths(std::string text, const std::vector<std::string>& spellings, const std::string& name) {
  const auto boundary = [](char c) {
    return c == '/' || c == ' ' || c == ')' || c == '\'' || c == '"' || c == ',' || c == ';' || c == ':';
  };
  for (const auto& s : spellings) {
    std::size_t from = 0;
    for (std::size_t at; (at = text.find(s, from)) != std::string::npos;) {
      // Only where the spelling is a whole path or a path's head, not inside a longer name.
      const std::size_t end = at + s.size();
      if (end < text.size() && !boundary(text[end])) {
        from = at + 1;
        continue;
      }
      text.replace(at, s.size(), name);
      from = at + name.size();
    }
  }
  const auto starts_word = [&](std::size_t i) {
    if (i == 0) return true;
    const char c = text[i - 1];
    return c == ' ' || c == '\t' || c == '(' || c == '\'' || c == '"' || c == '=' || c == '[' || c == ',' || c == ':';
  };
  const auto ends_word = [](char c) { return c == ' ' || c == '\t' || c == ')' || c == '\'' || c == '"' || c == ']' || c == ',' || c == ';'; };
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (text[i] == '/' && starts_word(i)) {
      std::size_t j = i;
      while (j < text.size() && !ends_word(text[j])) ++j;
      std::string path = text.substr(i, j - i);
      while (path.size() > 1 && (path.back() == '/' || path.back() == '.' || path.back() == ':')) path.pop_back();
      if (path.size() <= 1) {  // a lone "/": no path
        out += text[i++];
        continue;
      }
      out += path.substr(path.find_last_of('/') + 1);
      out += text.substr(i + path.size(), j - i - path.size());  // what followed the path in the word (".", ":")
      i = j;
      continue;
    }
    out += text[i++];
  }
  return out;
}

}  // namespace swarm::view
