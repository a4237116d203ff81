// The one checked path for YAML input (deploy/scenario/yaml_input.hpp), and a
// seeded mutation fuzz of every reader behind it: whatever the text, a reader
// returns a value or throws ScenarioError with one line; nothing else escapes.
#include "scenario/yaml_input.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "scenario/faults.hpp"
#include "scenario/scenario.hpp"

namespace swarm::scenario {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlInput, ComplexKeysAreRejectedWithTheirPlace) {
  const auto e = error_of([] { parse_yaml("{kind: loss, [p]: 0.2}", "swarm fault", "fault"); });
  EXPECT_NE(e.find("swarm fault: key 'fault.?': value '[p]'"), std::string::npos) << e;
  EXPECT_NE(e.find("plain name"), std::string::npos) << e;
  const auto nested = error_of([] { parse_yaml("a:\n  b:\n    ? {x: 1}\n    : 2\n", "f.yaml"); });
  EXPECT_NE(nested.find("f.yaml: key 'a.b.?'"), std::string::npos) << nested;
}

TEST(YamlInput, DuplicateKeysAndExtraDocumentsAreRefusedWithTheirLines) {
  const auto dup = error_of([] { parse_yaml("robots: 5\nsteps: 10\nrobots: 6\n", "s.yaml"); });
  EXPECT_EQ(dup, "s.yaml: key 'robots': value '6': given twice (lines 1 and 3)");
  const auto nested = error_of([] { parse_yaml("noise:\n  level: 0.1\n  level: 0.2\n", "s.yaml"); });
  EXPECT_EQ(nested, "s.yaml: key 'noise.level': value '0.2': given twice (lines 2 and 3)");
  const auto docs = error_of([] { parse_yaml("robots: 5\n---\nrobots: 6\n", "s.yaml"); });
  EXPECT_NE(docs.find("s.yaml: key '': "), std::string::npos) << docs;
  EXPECT_NE(docs.find("more than one YAML document (the second from line 2)"), std::string::npos) << docs;
  EXPECT_EQ(parse_yaml("---\nrobots: 5\n", "s.yaml")["robots"].as<int>(), 5) << "one document with its marker";
  // Through a scenario file too.
  EXPECT_NE(error_of([] { load_text("robots: 5\nrobots: 6\n", "t.yaml", {}); }).find("given twice"), std::string::npos);
}

TEST(YamlInput, DepthSizeAndBinaryAreBounded) {
  std::string deep(kMaxYamlDepth + 5, '[');
  deep += std::string(kMaxYamlDepth + 5, ']');
  EXPECT_NE(error_of([&] { parse_yaml(deep, "x"); }).find("nested deeper"), std::string::npos);
  EXPECT_NE(error_of([] { parse_yaml(std::string(kMaxYamlBytes + 1, 'a'), "x"); }).find("longer than"), std::string::npos);
  EXPECT_NE(error_of([] { parse_yaml(std::string("a: 1\0b", 6), "x"); }).find("NUL"), std::string::npos);
  EXPECT_NE(error_of([] { parse_yaml("a: [1, 2", "x"); }).find("not valid YAML"), std::string::npos);
  EXPECT_EQ(parse_yaml("a: {b: [1, 2]}", "x")["a"]["b"][1].as<int>(), 2);
}

TEST(YamlInput, OnlyRegularFilesOfBoundedSizeAreRead) {
  EXPECT_NE(error_of([] { read_input_file("/dev/zero", "scenario"); }).find("not a regular file"), std::string::npos);
  EXPECT_NE(error_of([] { read_input_file("/tmp", "scenario"); }).find("not a regular file"), std::string::npos);
  EXPECT_NE(error_of([] { read_input_file("/nonexistent/x.yaml", "scenario"); }).find("cannot read"), std::string::npos);
  const fs::path big = fs::temp_directory_path() / ("swarm-big-" + std::to_string(getpid()) + ".yaml");
  {
    std::ofstream out(big);
    out << std::string(kMaxYamlBytes + 10, '#');
  }
  const auto e = error_of([&] { read_input_file(big.string(), "scenario"); });
  EXPECT_NE(e.find(big.string() + ": key 'scenario'"), std::string::npos) << e;
  EXPECT_NE(e.find("larger than"), std::string::npos) << e;
  fs::remove(big);
}

TEST(YamlInput, EveryReaderGivesOneLineForBadShapes) {
  for (const std::string text : {"5", "[1, 2]", "robots: [1]", "robots: {a: 1}", "? [a]\n: 1", "noise: 3",
                                 "faults: 7", "faults: [{at: [1]}]", "beacon: [1, 2]", "initial_poses: {a: 1}"}) {
    const auto e = error_of([&] { load_text(text, "t.yaml", {}); });
    EXPECT_EQ(e.rfind("t.yaml", 0), 0u) << text << " -> " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  for (const std::string set : {"robots={[x]: 1}", "{a}=1", "noise.level=[", "=3", "beacon.x.y=1"}) {
    const auto e = error_of([&] { load(std::nullopt, {set}); });
    EXPECT_FALSE(e.empty()) << set;
  }
}

/// Shipped scenarios and fault commands, mutated byte by byte.
std::vector<std::string> corpus() {
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(SWARM_SCENARIOS_DIR)) {
    std::ifstream in(entry.path());
    std::stringstream ss;
    ss << in.rdbuf();
    out.push_back(ss.str());
  }
  return out;
}

std::string mutate(std::string s, std::mt19937_64& rng) {
  static const std::string alphabet = "{}[]:,-?&*!|>'\"#\n\t 0123456789.eE+abkz%@`";
  const int edits = 1 + static_cast<int>(rng() % 8);
  for (int k = 0; k < edits && !s.empty(); ++k) {
    const std::size_t at = rng() % s.size();
    const char c = alphabet[rng() % alphabet.size()];
    switch (rng() % 4) {
      case 0: s[at] = c; break;
      case 1: s.insert(s.begin() + static_cast<std::ptrdiff_t>(at), c); break;
      case 2: s.erase(at, 1 + rng() % 6); break;
      default: s.insert(at, s.substr(rng() % s.size(), rng() % 40)); break;
    }
  }
  return s;
}

/// Runs f on text; anything but a value or a ScenarioError fails the test.
template <class F>
void survives(const std::string& what, const std::string& text, F&& f) {
  try {
    f(text);
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << what << ": " << text;
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << " threw " << e.what() << " on:\n" << text;
  }
}

TEST(YamlFuzz, MutatedScenariosAndFaultsNeverEscapeAsAnythingButOneLine) {
  // SWARM_FUZZ_CASES raises the count (CI runs the default; a long run finds more).
  const char* env = std::getenv("SWARM_FUZZ_CASES");
  const int cases = env ? std::atoi(env) : 4000;
  std::mt19937_64 rng(20261215);
  const auto seeds = corpus();
  ASSERT_FALSE(seeds.empty());
  const std::vector<std::string> faults = {"{at: 10, kind: loss, p: 0.2, senders: [1, 2]}",
                                           "{at: 5, duration: 100, kind: partition, line: {angle: 90}}",
                                           "{kind: kill, robot: 3}", "{kind: range, robots: '0-4', factor: 0.5}"};
  for (int i = 0; i < cases; ++i) {
    const std::string text = mutate(seeds[static_cast<std::size_t>(i) % seeds.size()], rng);
    survives("load_text", text, [](const std::string& t) { load_text(t, "fuzz.yaml", {}); });
    const std::string fault = mutate(faults[static_cast<std::size_t>(i) % faults.size()], rng);
    survives("parse_fault_words", fault, [](const std::string& t) { parse_fault_words({t}, "swarm fault", 20, 0); });
    survives("--set", fault, [](const std::string& t) { load(std::nullopt, {"faults=[" + t + "]"}); });
  }
}

}  // namespace
}  // namespace swarm::scenario
