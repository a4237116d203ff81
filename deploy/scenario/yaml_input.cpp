#include "scenario/yaml_input.hpp"

#include <sys/stat.h>
#include <yaml-cpp/eventhandler.h>

#include <fstream>
#include <map>
#include <sstream>

#include "scenario/scenario.hpp"
#include "scenario/yaml_text.hpp"

namespace swarm::scenario {
namespace {

/// A value for an error line: at most 80 characters of the text, control characters as '?'.
std::string excerpt(const std::string& text) {
  std::string out;
  for (char c : text.substr(0, 80)) {
    const auto u = static_cast<unsigned char>(c);
    out += (c == '\n' || c == '\r' || c == '\t') ? ' ' : (u < 0x20 || u == 0x7f) ? '?' : c;
  }
  if (text.size() > 80) out += "...";
  return out;
}

/// Remembers where the last document began; ignores everything else.
struct DocumentStarts : YAML::EventHandler {
  int line = -1;
  void OnDocumentStart(const YAML::Mark& m) override { line = m.line; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

struct TreeCheck {
  const std::string& origin;
  std::size_t nodes = 0;

  [[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& why) const {
    throw ScenarioError(origin + ": key '" + key + "': value '" + value + "': " + why);
  }

  void walk(const YAML::Node& n, const std::string& path, int depth) {
    if (++nodes > kMaxYamlNodes) fail(path, "", "more than " + std::to_string(kMaxYamlNodes) + " values");
    if (depth > kMaxYamlDepth) fail(path, describe(n).substr(0, 80), "nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
    if (n.IsSequence()) {
      std::size_t i = 0;
      for (const auto& item : n) walk(item, path + "[" + std::to_string(i++) + "]", depth + 1);
    } else if (n.IsMap()) {
      std::map<std::string, int> lines;  // key -> the line it was first given on
      for (const auto& kv : n) {
        if (!kv.first.IsScalar()) {
          fail(path.empty() ? "?" : path + ".?", describe(kv.first).substr(0, 80), "a key must be a plain name, not a list or a map");
        }
        const std::string name = kv.first.Scalar();
        const int line = kv.first.Mark().line + 1;
        if (const auto [it, fresh] = lines.emplace(name, line); !fresh) {
          // yaml-cpp keeps both; which one a reader sees depends on the reader: refuse.
          fail(path.empty() ? name : path + "." + name, describe(kv.second).substr(0, 80),
               "given twice (lines " + std::to_string(it->second) + " and " + std::to_string(line) + ")");
        }
        walk(kv.second, path.empty() ? name : path + "." + name, depth + 1);
      }
    }
  }
};

}  // namespace

YAML::Node parse_yaml(const std::string& text, const std::string& origin, const std::string& key) {
  if (text.size() > kMaxYamlBytes) {
    throw ScenarioError(origin + ": key '" + key + "': value '" + excerpt(text) + "': longer than " +
                        std::to_string(kMaxYamlBytes) + " bytes");
  }
  if (text.find('\0') != std::string::npos) {
    throw ScenarioError(origin + ": key '" + key + "': value '" + excerpt(text) + "': not text (a NUL byte)");
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
    // A second document would be ignored without a word: refused. Events only, two
    // documents at most (YAML::LoadAll's loop does not end on some malformed texts).
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentStarts starts;
    if (parser.HandleNextDocument(starts) && parser.HandleNextDocument(starts)) {
      throw ScenarioError(origin + ": key '" + key + "': value '" + excerpt(text) +
                          "': more than one YAML document (the second from line " + std::to_string(starts.line + 1) + ")");
    }
  } catch (const YAML::Exception& e) {
    throw ScenarioError(origin + ": key '" + key + "': value '" + excerpt(text) + "': not valid YAML (line " +
                        std::to_string(e.mark.line + 1) + ")");
  }
  TreeCheck check{origin};
  try {
    check.walk(root, key, 0);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(origin + ": key '" + key + "': value '" + excerpt(text) + "': not usable YAML (" + e.msg + ")");
  }
  return root;
}

std::string read_input_file(const std::string& path, const std::string& key) {
  struct stat st {};
  auto fail = [&](const std::string& why) -> std::string {
    throw ScenarioError(path + ": key '" + key + "': value '" + path + "': " + why);
  };
  if (stat(path.c_str(), &st) != 0) return fail("cannot read the file");
  if (!S_ISREG(st.st_mode)) return fail("not a regular file");
  if (static_cast<std::size_t>(st.st_size) > kMaxYamlBytes) return fail("larger than " + std::to_string(kMaxYamlBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail("cannot read the file");
  std::string text;
  text.resize(kMaxYamlBytes + 1);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxYamlBytes) return fail("larger than " + std::to_string(kMaxYamlBytes) + " bytes");
  return text;
}

}  // namespace swarm::scenario
