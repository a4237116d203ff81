// The command-line conventions of every binary (README "Exit codes"): --version
// prints the project version and the commit it was built from, --help the
// options on stdout with exit 0, a bad argument one line on stderr and exit 2;
// `swarm` alone lists its commands; swarm watch / swarm report --help show the
// tools' own options.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "common/version.hpp"
#include "harness.hpp"

namespace swarm::test {
namespace {

namespace fs = std::filesystem;

std::size_t lines_of(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n' ? 1 : 0;
  return n + (!text.empty() && text.back() != '\n' ? 1 : 0);
}

/// Every binary a user may start, and one option its --help must show.
struct Binary {
  std::string name;
  std::string option;
};
const std::vector<Binary>& binaries() {
  static const std::vector<Binary> b = {{"swarm", "run"},          {"world_server", "--run-dir"},
                                        {"monitor", "--resume"},    {"robot_agent", "--scenario"},
                                        {"swarm_watch", "--timeout"}, {"swarm_floor", "--out"},
                                        {"neighbour_keeper", "--lease"}};
  return b;
}

bool have_python() { return access("/usr/bin/python3", X_OK) == 0; }
bool have_node() { return system("node --version > /dev/null 2>&1") == 0; }

TEST(Cli, EveryBinaryPrintsTheVersionAndTheCommitItWasBuiltFrom) {
  EXPECT_TRUE(std::regex_match(std::string(commit()), std::regex("[0-9a-f]{4,40}|unknown"))) << commit();
  EXPECT_TRUE(std::regex_match(std::string(version()), std::regex("[0-9]+\\.[0-9]+\\.[0-9]+"))) << version();
  for (const auto& b : binaries()) {
    const auto r = run_program(bin_dir() + "/" + b.name, {"--version"}, 30.0);
    EXPECT_EQ(r.code, 0) << b.name << ": " << r.err;
    EXPECT_EQ(r.out, b.name + " " + version() + " (commit " + commit() + ")\n") << b.name;
    EXPECT_EQ(r.err, "") << b.name;
  }
  if (have_python()) {
    const auto r = run_swarm({"report", "--version"}, 30.0);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, std::string("swarm_report ") + version() + " (commit " + commit() + ")\n");
  }
  // The tools the launcher hands over to answer for themselves, under the launcher's name too.
  std::vector<std::pair<std::vector<std::string>, std::string>> tools = {{{"view", "--version"}, "swarm_view"},
                                                                         {{"watch", "--version"}, "swarm_watch"}};
  if (have_node()) tools.push_back({{"export", "--version"}, "swarm_export"});
  for (const auto& [args, name] : tools) {
    const auto r = run_swarm(args, 30.0);
    EXPECT_EQ(r.code, 0) << args[0] << ": " << r.err;
    EXPECT_EQ(r.out, name + " " + version() + " (commit " + commit() + ")\n") << args[0];
    EXPECT_EQ(r.err, "") << args[0];
  }
}

TEST(Cli, HandedOverToolsShowTheirHelpUnderTheirCommandsName) {
  std::vector<std::pair<std::string, std::vector<std::string>>> tools = {{"view", {"Usage: swarm view", "--port", "--version"}}};
  if (have_node()) tools.push_back({"export", {"usage: swarm export", "--mcap", "--version"}});
  for (const auto& [cmd, want] : tools) {
    const auto r = run_swarm({cmd, "--help"}, 30.0);
    EXPECT_EQ(r.code, 0) << cmd << ": " << r.err;
    for (const auto& w : want) EXPECT_NE(r.out.find(w), std::string::npos) << w << " in:\n" << r.out;
    EXPECT_EQ(r.out.find(bin_dir()), std::string::npos) << "named by its build path:\n" << r.out;
  }
  if (have_python()) {
    const auto dir = fresh_dir("cli_sweep_report");
    fs::create_directories(dir + "/sweep");
    std::ofstream(dir + "/sweep/sweep.json") << "{}";
    // swarm report on a sweep folder: the sweep report's own options, one line on a bad one.
    const auto h = run_swarm({"report", dir + "/sweep", "--help"}, 30.0);
    EXPECT_EQ(h.code, 0) << h.err;
    EXPECT_NE(h.out.find("--lines"), std::string::npos) << h.out;
    EXPECT_NE(h.out.find("--version"), std::string::npos) << h.out;
    const auto bad = run_swarm({"report", dir + "/sweep", "--bogus"}, 30.0);
    EXPECT_EQ(bad.code, 2) << bad.err;
    EXPECT_EQ(lines_of(bad.err), 1u) << bad.err;
  }
}

TEST(Cli, HelpShowsTheOptionsAndExitsZero) {
  for (const auto& b : binaries()) {
    const auto r = run_program(bin_dir() + "/" + b.name, {"--help"}, 30.0);
    EXPECT_EQ(r.code, 0) << b.name << ": " << r.err;
    EXPECT_NE(r.out.find(b.option), std::string::npos) << b.name << ":\n" << r.out;
    EXPECT_NE(r.out.find("--version"), std::string::npos) << b.name << ":\n" << r.out;
  }
  // The launcher hands --help over to its tools.
  const auto watch = run_swarm({"watch", "--help"}, 30.0);
  EXPECT_EQ(watch.code, 0) << watch.err;
  for (const char* o : {"run_dir", "--timeout", "--dds-config"}) {
    EXPECT_NE(watch.out.find(o), std::string::npos) << o << " in:\n" << watch.out;
  }
  if (have_python()) {
    const auto report = run_swarm({"report", "--help"}, 30.0);
    EXPECT_EQ(report.code, 0) << report.err;
    for (const char* o : {"usage: swarm report", "RUN_DIR", "--out", "--steps", "--version"}) {
      EXPECT_NE(report.out.find(o), std::string::npos) << o << " in:\n" << report.out;
    }
  }
  const auto run = run_swarm({"run", "--help"}, 30.0);
  EXPECT_EQ(run.code, 0);
  EXPECT_NE(run.out.find("Usage: swarm run"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("--set"), std::string::npos) << run.out;
}

TEST(Cli, SwarmAloneListsItsCommandsAndExitsTwo) {
  const auto r = run_swarm({}, 30.0);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  for (const char* c : {"Usage: swarm", "run", "agents", "fault", "watch", "report", "evolve", "Exit codes"}) {
    EXPECT_NE(r.err.find(c), std::string::npos) << c << " in:\n" << r.err;
  }
}

TEST(Cli, EveryBadArgumentIsOneLineAndExitTwo) {
  const auto dir = fresh_dir("cli_bad");
  struct Case {
    std::string exe;
    std::vector<std::string> args;
    std::string needle;
  };
  std::vector<Case> cases;
  for (const auto& b : binaries()) {
    cases.push_back({b.name, {"--no-such-option"}, b.name + ": "});
  }
  const std::vector<Case> more = {
      {"world_server", {"--scenario", "s.yaml", "--run-dir", dir, "--domain", "x"}, "--domain"},
      {"world_server", {}, "--scenario is required"},
      {"monitor", {"--run-dir", dir}, "--scenario is required"},
      {"robot_agent", {"--scenario", "s.yaml", "--id", "one"}, "--id"},
      {"robot_agent", {"--scenario", "s.yaml", "--id", "0", "--k", "3"}, "robot_agent: "},
      {"swarm_watch", {}, "run_dir is required"},
      {"swarm_floor", {"--robots", "3"}, "--out is required"},
      {"swarm", {"run", "--robots", "x"}, "--robots"},
      {"swarm", {"run", "--mode"}, "--mode"},
      {"swarm", {"agents"}, "swarm: "},
      {"swarm", {"fault"}, "swarm: "},
      {"swarm", {"evolve"}, "swarm: "},
      {"swarm", {"explode"}, "swarm: "},
      {"swarm", {"run", "--steps", "100000000000"}, "key 'steps': value '100000000000': out of range [1, 1000000000]"},
      {"swarm", {"run", "--steps", "-5"}, "key 'steps': value '-5': out of range"},
      {"swarm", {"run", "--steps", "nan"}, "--steps"},
      {"swarm", {"run", "--robots", "0"}, "key 'robots': value '0': out of range [1, 5000]"},
      {"swarm", {"run", "--robots", "1e9"}, "robots"},
      {"swarm", {"run", "--lease", "nan"}, "--lease: value 'nan': out of range [0.01, 600]"},
      {"swarm", {"run", "--lease", "inf"}, "--lease: value 'inf': out of range"},
      {"swarm", {"run", "--startup-timeout", "-1"}, "--startup-timeout: value '-1': out of range"},
      {"swarm", {"run", "--shard-size", "1e12"}, "--shard-size"},
      {"swarm", {"run", "--set", "comm_range=.nan"}, "key 'comm_range'"},
      {"swarm", {"fault", "r", "loss", "--timeout", "nan"}, "--timeout: value 'nan'"},
      {"swarm", {"evolve", "e.yaml", "--jobs", "-3"}, "--jobs: value '-3'"},
      {"world_server", {"--lease", "inf"}, "world_server: --lease: value 'inf': out of range"},
      {"world_server", {"--startup-timeout", "-3"}, "--startup-timeout: value '-3'"},
      {"monitor", {"--lease", "nan"}, "monitor: --lease: value 'nan'"},
      {"robot_agent", {"--lease", "-1", "--id", "0"}, "--lease: value '-1'"},
      {"swarm_watch", {"r", "--timeout", "nan"}, "--timeout: value 'nan'"},
      {"swarm", {"run", "--lease", "-1"}, "--lease: value '-1': out of range [0.01, 600]"},
      {"swarm", {"run", "--lease", "1e308"}, "--lease: value '1e308': out of range [0.01, 600]"},
      {"swarm", {"run", "--startup-timeout", "nan"}, "--startup-timeout: value 'nan': out of range"},
      {"swarm", {"run", "--shard-size", "0"}, "--shard-size: value '0': out of range [1, 5000]"},
      // The processes the launcher starts check their numbers too (a launcher of another build, a hand).
      {"world_server", {"--scenario", "s.yaml", "--run-dir", dir, "--domain", "-5"}, "--domain: value '-5': out of range [0, 230]"},
      {"world_server", {"--scenario", "s.yaml", "--run-dir", dir, "--shard-size", "0"}, "--shard-size: value '0'"},
      {"world_server", {"--scenario", "s.yaml", "--run-dir", dir, "--launch-epoch", "nan"}, "--launch-epoch: value 'nan'"},
      {"monitor", {"--scenario", "s.yaml", "--run-dir", dir, "--world-timeout", "nan"}, "--world-timeout: value 'nan'"},
      {"monitor", {"--scenario", "s.yaml", "--run-dir", dir, "--domain", "231"}, "--domain: value '231'"},
      {"robot_agent", {"--scenario", "s.yaml", "--id", "0", "--domain", "-1"}, "--domain: value '-1'"},
      {"swarm", {"runn"}, "swarm: 'runn' is not a command; did you mean 'run'?"},
      {"swarm", {"run", "--set", "betta=3"}, "key 'betta': value '3': unknown key; did you mean 'beta'?"},
      {"swarm", {"run", "--set", "noise.levle=0.1"}, "unknown key; did you mean 'level'?"},
      {"swarm", {"watch"}, "run_dir is required"},
  };
  cases.insert(cases.end(), more.begin(), more.end());
  if (have_python()) {
    cases.push_back({"swarm", {"report"}, "swarm_report: "});
    cases.push_back({"swarm", {"report", dir, "--bogus"}, "unrecognized arguments: --bogus"});
  }
  for (const auto& c : cases) {
    std::string shown = c.exe;
    for (const auto& a : c.args) shown += " " + a;
    const auto r = run_program(bin_dir() + "/" + c.exe, c.args, 30.0);
    EXPECT_EQ(r.code, 2) << shown << ": " << r.err;
    EXPECT_EQ(lines_of(r.err), 1u) << shown << ":\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << shown << ":\n" << r.err;
    EXPECT_EQ(r.out, "") << shown;
  }
}

/// Every input file, whichever command reads it, passes one checked path: a
/// regular file of bounded size and depth whose own values are checked, else
/// one line naming the file, the key and the value, exit 2, nothing started.
TEST(Cli, EveryInputFilesEdgesAreOneLineExitTwoAndStartNothing) {
  const auto dir = fresh_dir("cli_files");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  const std::string fifo = dir + "/fifo.yaml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string folder = dir + "/folder.yaml";
  fs::create_directories(folder);
  const std::string big = write("big.yaml", "robots: 5\n# " + std::string(1 << 20, 'x') + "\n");
  std::string deep_text = "a: ";
  for (int i = 0; i < 40; ++i) deep_text += "[";
  for (int i = 0; i < 40; ++i) deep_text += "]";
  const std::string deep = write("deep.yaml", deep_text + "\n");
  const std::string scalar = write("scalar.yaml", "5\n");
  const std::string bad_robots = write("bad_robots.yaml", "robots: -3\nsteps: 100\n");
  const std::string complex_hosts = write("complex_hosts.yaml", "? [a, b]\n: 1\n");
  const std::string measures = write("measures.yaml", "seeds: [1]\nsteps: 100\nset: {robots: 3}\nmeasures: [edge_conectivity]\n");
  const std::string windows = write("windows.yaml", "seeds: [1]\nsteps: 100\nset: {robots: 3}\nwindows: {arae: final}\n");
  // A run folder as swarm fault reads it (its scenario), no run behind it.
  fs::create_directories(dir + "/ended");
  write("ended/scenario.yaml", "robots: 3\n");
  struct Case {
    std::vector<std::string> args;
    std::string needle;
  };
  std::vector<Case> cases;
  int out = 0;
  auto run_out = [&] { return dir + "/out" + std::to_string(out++); };
  for (const auto& [file, why] : std::vector<std::pair<std::string, std::string>>{
           {fifo, "not a regular file"}, {"/dev/zero", "not a regular file"}, {folder, "not a regular file"},
           {big, "larger than 1048576 bytes"}, {deep, "nested deeper than 32 levels"}}) {
    const bool whole = why.rfind("nested", 0) != 0;  // a read error names the file as the value
    auto needle = [&](const std::string& key) {
      if (whole) return file + ": key '" + key + "': value '" + file + "': ";
      return file + ": key '" + (key == "(file)" ? "(file)." : "") + "a[0][0][0]";  // the path into the tree
    };
    cases.push_back({{"run", file, "--out", run_out()}, needle("scenario")});
    cases.push_back({{"run", file, "--out", run_out()}, why});
    cases.push_back({{"sweep", file, "--out", run_out()}, needle("sweep")});
    cases.push_back({{"evolve", file, "--out", run_out()}, needle("config")});
    cases.push_back({{"run", "--hosts", file, "--out", run_out()}, needle("(file)")});
    cases.push_back({{"run", "--hosts", file, "--out", run_out()}, why});
  }
  // A scenario whose root is no map: the file named, whatever overrides it.
  for (const std::vector<std::string>& o : std::vector<std::vector<std::string>>{
           {}, {"--set", "beta=2"}, {"--robots", "3"}, {"--steps", "10"}, {"--seed", "4"}, {"--mode", "realtime"}}) {
    std::vector<std::string> args = {"run", scalar, "--out", run_out()};
    args.insert(args.end(), o.begin(), o.end());
    cases.push_back({args, scalar + ": key '': value '5': expected a map"});
  }
  // The file's own value is checked even where an option overrides it.
  cases.push_back({{"run", bad_robots, "--robots", "5", "--out", run_out()},
                   bad_robots + ": key 'robots': value '-3': out of range [1, 5000]"});
  cases.push_back({{"run", bad_robots, "--set", "robots=5", "--out", run_out()}, bad_robots + ": key 'robots': value '-3'"});
  cases.push_back({{"run", "--hosts", complex_hosts, "--out", run_out()},
                   complex_hosts + ": key '(file).?': value '[a, b]': a key must be a plain name"});
  cases.push_back({{"fault", dir + "/ended", "loss", "p=0.0", "p=0.5"}, "swarm fault: key 'p': value '0.5': given twice"});
  cases.push_back({{"fault", dir + "/ended", "loss", "kind=delay"}, "key 'kind': value 'delay': given twice"});
  cases.push_back({{"sweep", measures, "--out", run_out()},
                   measures + ": key 'measures[0]': value 'edge_conectivity': not a measure of a run"});
  cases.push_back({{"sweep", measures, "--out", run_out()}, "did you mean 'edge_connectivity'?"});
  cases.push_back({{"sweep", windows, "--out", run_out()}, windows + ": key 'windows.arae': value 'final': not a column of metrics.csv"});
  // A good sweep file with bad numbers beside it.
  const std::string sweep = write("sweep.yaml", "seeds: [1]\nsteps: 100\nset: {robots: 3}\n");
  cases.push_back({{"sweep", sweep, "--jobs", "0", "--out", run_out()}, "--jobs: key 'jobs': value '0': out of range [1, 256]"});
  cases.push_back({{"sweep", sweep, "--check-per-cell", "-5", "--out", run_out()}, "--check-per-cell: key 'check_per_cell': value '-5'"});
  for (const auto& c : cases) {
    std::string shown = "swarm";
    for (const auto& a : c.args) shown += " " + a;
    const auto r = run_swarm(c.args, 30.0);
    EXPECT_EQ(r.code, 2) << shown << ": " << r.err;
    EXPECT_EQ(lines_of(r.err), 1u) << shown << ":\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << shown << ":\n" << r.err;
    EXPECT_EQ(r.err.find("yaml-cpp"), std::string::npos) << shown << ": yaml-cpp's own words:\n" << r.err;
  }
  for (int i = 0; i < out; ++i) EXPECT_FALSE(fs::exists(dir + "/out" + std::to_string(i))) << "out" << i << " was made";
  EXPECT_TRUE(processes_with(dir).empty()) << "a process of a refused command still runs";
}

}  // namespace
}  // namespace swarm::test
