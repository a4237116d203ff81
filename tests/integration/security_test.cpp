// DDS Security over real processes: a secured lockstep run records exactly what
// the same seed records without security; intruders without the run's
// credentials, with another run's, or with one agent's, change nothing.
#include <gtest/gtest.h>

#include <iostream>
#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "harness.hpp"
#include "launcher/security.hpp"

namespace swarm::test {
namespace {

namespace fs = std::filesystem;

// Long enough (about 3 s on a quiet 2-core machine) for an intruder to join and
// try for a second while the run goes on.
const std::vector<std::string> kRun = {"run", "--robots", "20", "--steps", "60000", "--seed", "11", "--quiet", "--security", "on"};

nlohmann::json summary(const std::string& dir) { return nlohmann::json::parse(read_file(dir + "/summary.json")); }

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

/// The record of the same seed without security, made once.
const std::string& baseline() {
  static const std::string dir = [] {
    const auto d = fresh_dir("security-baseline");
    auto args = with(kRun, {"--out", d + "/run"});
    args[args.size() - 3] = "off";  // --security off
    const auto r = run_swarm(args, 120.0);
    EXPECT_EQ(r.code, 0) << r.err;
    return d + "/run";
  }();
  return dir;
}

void expect_same_record(const std::string& run) {
  EXPECT_EQ(read_file(run + "/metrics.csv"), read_file(baseline() + "/metrics.csv"));
  EXPECT_EQ(read_file(run + "/poses.csv"), read_file(baseline() + "/poses.csv"));
  EXPECT_FALSE(read_file(run + "/metrics.csv").empty());
}

std::string strip_security(std::string xml) {
  const auto a = xml.find("    <Security>");
  const auto b = xml.find("</Security>\n");
  if (a != std::string::npos && b != std::string::npos) xml.erase(a, b + 12 - a);
  return xml;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

/// Runs the intruder with Cyclone configuration `xml` on the run's domain; its counts.
std::map<std::string, long> intrude(const std::string& dir, const std::string& run, const std::string& xml, int claim) {
  const std::string cfg = dir + "/intruder.xml";
  std::ofstream(cfg) << xml;
  std::string domain = read_file(run + "/dds/domain");
  domain = domain.substr(0, domain.find('\n'));
  const std::string cmd = "CYCLONEDDS_URI=file://" + cfg + " " + bin_dir() + "/intruder " + domain + " " +
                          std::to_string(claim) + " 1.0 2>" + dir + "/intruder.err";
  std::map<std::string, long> out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char line[512] = "";
  if (std::fgets(line, sizeof line, p)) {
    std::istringstream in(line);
    std::string kv;
    while (in >> kv) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos) continue;
      const std::string v = kv.substr(eq + 1);
      out[kv.substr(0, eq)] = v == "ok" ? 1 : v == "denied" ? 0 : std::stol(v);
    }
  }
  EXPECT_EQ(pclose(p), 0) << read_file(dir + "/intruder.err");
  return out;
}

/// A secured run with an intruder configured by `config(run)` during its stepping; returns the run folder.
template <class Config, class Check>
std::string run_with_intruder(const std::string& name, Config&& config, int claim, Check&& check) {
  const auto dir = fresh_dir(name);
  const std::string run = dir + "/run";
  const pid_t pid = start_swarm(with(kRun, {"--out", run}), dir);
  EXPECT_TRUE(eventually([&] { return fs::exists(run + "/progress"); }, 60.0));
  const auto counts = intrude(dir, run, config(run), claim);
  EXPECT_FALSE(fs::exists(run + "/summary.json")) << "the run ended before the intruder was done: lengthen kRun";
  EXPECT_EQ(wait_swarm(pid, 120.0), 0) << read_file(dir + "/launcher.err");
  {
    // For the record (the closing figures): what it tried and what the run refused.
    std::string line = name + ":";
    for (const auto& [k, v] : counts) line += " " + k + "=" + std::to_string(v);
    const auto j = summary(run);
    line += " rejected_messages=" + j["rejected_messages"].dump() + " dropped_messages=" + j["dropped_messages"].dump();
    std::cout << line << "\n";
  }
  check(counts, summary(run));
  expect_same_record(run);
  return run;
}

TEST(Security, SecuredLockstepRunRecordsWhatAnUnsecuredOneDoes) {
  const auto dir = fresh_dir("security-on");
  const std::string run = dir + "/run";
  const auto r = run_swarm(with(kRun, {"--out", run}), 120.0);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(summary(run)["security"], "on");
  // One host without --security: off (loopback only), and summary.json says so.
  const auto plain = run_swarm({"run", "--robots", "2", "--steps", "10", "--quiet", "--out", dir + "/plain"}, 60.0);
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(summary(dir + "/plain")["security"], "off");
  EXPECT_FALSE(fs::exists(dir + "/plain/security"));
  EXPECT_EQ(summary(baseline())["security"], "off");
  EXPECT_FALSE(fs::exists(baseline() + "/security"));
  expect_same_record(run);
  // The credentials: a folder and files for the owner only, one identity per role and robot.
  struct stat st{};
  ASSERT_EQ(stat((run + "/security").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  int files = 0;
  for (const auto& e : fs::directory_iterator(run + "/security")) {
    ASSERT_EQ(stat(e.path().c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600u) << e.path();
    ++files;
  }
  EXPECT_EQ(files, 2 + 3 * (4 + 20)) << "ca.cert.pem, governance.p7s, cert/key/permissions per identity";
  EXPECT_FALSE(fs::exists(run + "/security/ca.key.pem")) << "the CA's key stays in the launcher's memory";
  const std::string perm = read_file(run + "/security/robot-3.perm.p7s");
  EXPECT_NE(perm.find("<subject_name>CN=robot-3,O=swarm run</subject_name>"), std::string::npos) << perm;
  EXPECT_NE(perm.find("<partition>r3</partition>"), std::string::npos);
  EXPECT_NE(perm.find("pkcs7-signature"), std::string::npos) << "S/MIME, signed";
  EXPECT_NE(read_file(run + "/dds/world.xml").find("<Security>"), std::string::npos);
}

TEST(Security, IntruderWithoutCredentialsMatchesNothing) {
  run_with_intruder("security-no-credentials",
                    [](const std::string& run) { return strip_security(read_file(run + "/dds/watch.xml")); }, 5,
                    [](const auto& c, const nlohmann::json& s) {
                      EXPECT_EQ(c.at("participant"), 1);
                      EXPECT_EQ(c.at("denied"), 0) << "its own participant allows everything";
                      EXPECT_GT(c.at("written"), 0) << "it forged snapshots, orders, frames, replies, metrics";
                      EXPECT_EQ(c.at("matched"), 0) << "no reader of the run matched its writers";
                      EXPECT_EQ(c.at("seen"), 0) << "it read no snapshot";
                      EXPECT_EQ(s["dropped_messages"], 0) << "nothing of it reached the world";
                      EXPECT_EQ(s["rejected_messages"].value("swarm_command", 0) + s["rejected_messages"].value("swarm_hello", 0), 0);
                    });
}

TEST(Security, IntruderWithAnotherRunsCredentialsMatchesNothing) {
  // A world identity, governance and permissions for the run's very domains,
  // made by another CA: its own CA vouches for them, the run's does not.
  const std::string other_pki = fs::absolute(fresh_dir("security-other-ca") + "/pki").string();
  run_with_intruder("security-other-ca-intruder",
                    [&](const std::string& run) {
                      const int domain = std::stoi(read_file(run + "/dds/domain"));
                      launcher::security::make_run_pki(other_pki, {domain, domain, 20, 32});
                      std::string xml = read_file(run + "/dds/watch.xml");
                      xml = replace_all(xml, fs::absolute(run + "/security").string() + "/", other_pki + "/");
                      return replace_all(xml, "/watcher.", "/world.");
                    },
                    5,
                    [](const auto& c, const nlohmann::json& s) {
                      EXPECT_EQ(c.at("participant"), 1);
                      EXPECT_EQ(c.at("matched"), 0);
                      EXPECT_EQ(c.at("seen"), 0);
                      EXPECT_EQ(s["dropped_messages"], 0);
                      EXPECT_EQ(s["rejected_messages"].value("swarm_command", 0) + s["rejected_messages"].value("swarm_hello", 0), 0);
                    });
}

TEST(Security, IntruderWithAnAgentsCredentialsCannotWriteWhatIsNotItsOwn) {
  // Robot 3's credentials, claiming robot 5: its own access control refuses the
  // topics, readers and writers robot 3 has no grant for; what it may write
  // (hello, commands) the world drops, counted, because robot 5 is another process.
  run_with_intruder("security-agent-credentials",
                    [](const std::string& run) { return replace_all(read_file(run + "/dds/watch.xml"), "/watcher.", "/robot-3."); },
                    5,
                    [](const auto& c, const nlohmann::json& s) {
                      EXPECT_EQ(c.at("participant"), 1);
                      EXPECT_EQ(c.at("tried"), 11);
                      // Denied: the snapshot, process, fault reply and metrics topics, robot 5's
                      // frame reader, a frame writer and a hello writer in robot 5's partition
                      // (robot 3 may say hello in r3 only). Allowed: the frame, command and
                      // hello topics and a command writer.
                      EXPECT_EQ(c.at("denied"), 7);
                      EXPECT_EQ(c.at("seen"), 0);
                      EXPECT_GE(c.at("written"), 1) << "at least one command";
                      const auto& r = s["rejected_messages"];
                      EXPECT_EQ(r.value("swarm_command", 0) + r.value("swarm_hello", 0), c.at("written"))
                          << "each forged hello and command is rejected: " << r.dump();
                    });
}

}  // namespace
}  // namespace swarm::test
