// DDS Security over real processes: a secured lockstep run records exactly what
// the same seed records without security; intruders without the run's
// credentials, with another run's, or with one agent's, change nothing.
#include <gtest/gtest.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <iostream>
#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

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

/// Runs the intruder with Cyclone configuration `xml` on the run's domain for
/// `seconds`, with `mode` (intruder.cpp: empty, or hijack/copy/fault and their arguments); its counts.
std::map<std::string, long> intrude(const std::string& dir, const std::string& run, const std::string& xml, int claim,
                                    double seconds = 1.0, const std::string& mode = "") {
  const std::string cfg = dir + "/intruder.xml";
  std::ofstream(cfg) << xml;
  std::string domain = read_file(run + "/dds/domain");
  domain = domain.substr(0, domain.find('\n'));
  const std::string cmd = "CYCLONEDDS_URI=file://" + cfg + " " + bin_dir() + "/intruder " + domain + " " +
                          std::to_string(claim) + " " + std::to_string(seconds) + " " + mode + " 2>" + dir +
                          "/intruder.err";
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

/// The DER encoding of a certificate's subject (what Cyclone hashes into the participant's GUID).
std::string subject_der(const std::string& pem_file) {
  FILE* f = std::fopen(pem_file.c_str(), "r");
  if (!f) return "";
  X509* x = PEM_read_X509(f, nullptr, nullptr, nullptr);
  std::fclose(f);
  if (!x) return "";
  unsigned char* p = nullptr;
  const int n = i2d_X509_NAME(X509_get_subject_name(x), &p);
  std::string der = n > 0 ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n)) : "";
  OPENSSL_free(p);
  X509_free(x);
  return der;
}

std::string hex(const std::array<unsigned char, 6>& p) {
  std::string s;
  char b[3];
  for (unsigned char c : p) std::snprintf(b, sizeof b, "%02x", c), s += b;
  return s;
}

TEST(Security, HandshakePrefixIsCyclonesAdjustedGuid) {
  // Debian's libddsc 0.10.2 traced (SWARM_DDS_TRACE) the world's participant of a run before
  // the handshake order as f7d8d0b3:338a....: its subject was O=swarm run,CN=world.
  X509_NAME* name = X509_NAME_new();
  X509_NAME_add_entry_by_txt(name, "O", MBSTRING_ASC, reinterpret_cast<const unsigned char*>("swarm run"), -1, -1, 0);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>("world"), -1, -1, 0);
  unsigned char* p = nullptr;
  const int n = i2d_X509_NAME(name, &p);
  ASSERT_GT(n, 0);
  EXPECT_EQ(hex(launcher::security::handshake_prefix(std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n)))),
            "f7d8d0b3338a");
  OPENSSL_free(p);
  X509_NAME_free(name);
}

TEST(Security, EveryParticipantSendsTheWorldItsHandshakeRequest) {
  // The lower prefix sends the request: every identity's below the world's, the
  // launcher's and the watcher's below the monitor's (launcher/security.hpp).
  const std::string dir = fresh_dir("security-order") + "/pki";
  launcher::security::make_run_pki(dir, {1, 10, 300, 32});
  auto prefix = [&](const std::string& id) { return launcher::security::handshake_prefix(subject_der(dir + "/" + id + ".cert.pem")); };
  const auto world = prefix("world"), monitor = prefix("monitor");
  EXPECT_GT(world, monitor) << hex(world) << " " << hex(monitor);
  for (const std::string id : {"launcher", "watcher"}) {
    EXPECT_GT(world, prefix(id)) << id;
    EXPECT_GT(monitor, prefix(id)) << id;
  }
  for (int i = 0; i < 300; ++i) EXPECT_GT(world, prefix(launcher::security::robot_identity(i))) << i;
  // Without the order the world's prefix is f7d8d0b3338a, below some robots' (robot-? of 300).
  int above = 0;
  for (int i = 0; i < 300; ++i) above += hex(prefix(launcher::security::robot_identity(i))) > "f7d8d0b3338a";
  EXPECT_GT(above, 0) << "the order was needed";
}

TEST(Security, SecuredLockstepRunRecordsWhatAnUnsecuredOneDoes) {
  const auto dir = fresh_dir("security-on");
  const std::string run = dir + "/run";
  const auto r = run_swarm(with(kRun, {"--out", run}), 120.0);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(summary(run)["security"], "on");
  EXPECT_EQ(summary(run)["authenticated"], true);
  EXPECT_EQ(r.out.find("unauthenticated"), std::string::npos) << r.out;
  // One host without --security: off (loopback only), and summary.json, the run's
  // first line and the summary's first line say the run was unauthenticated.
  const auto plain = run_swarm({"run", "--robots", "2", "--steps", "10", "--out", dir + "/plain"}, 60.0);
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(summary(dir + "/plain")["security"], "off");
  EXPECT_EQ(summary(dir + "/plain")["authenticated"], false);
  EXPECT_EQ(plain.err.rfind("[swarm] unauthenticated (--security off)", 0), 0u) << plain.err;
  const std::string first = plain.out.substr(0, plain.out.find('\n'));
  EXPECT_NE(first.find(", unauthenticated (--security off)"), std::string::npos) << plain.out;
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

TEST(Security, SecuredStartUpsHoldBesideBusyLoops) {
  // Issue 24: secured start-ups on a loaded machine once lost a robot at step 0.
  // Both cores taken by busy loops, three secured start-ups in a row: every
  // robot joins, none is lost, the run completes.
  CpuLoad load(2);
  for (int k = 0; k < 3; ++k) {
    const auto dir = fresh_dir("security-busy-" + std::to_string(k));
    const auto r = run_swarm({"run", "--robots", "20", "--steps", "300", "--seed", std::to_string(40 + k), "--security",
                              "on", "--quiet", "--out", dir + "/run"},
                             240.0);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto s = summary(dir + "/run");
    EXPECT_EQ(s["status"], "completed") << k;
    EXPECT_EQ(s["agents_joined"], 20) << k;
    EXPECT_EQ(s["alive"], 20) << k;
    EXPECT_EQ(read_file(dir + "/run/events.csv").find("robot_lost"), std::string::npos) << k;
    EXPECT_EQ(read_file(dir + "/run/logs/world.log").find("handshake"), std::string::npos)
        << "no handshake failed or timed out: " << read_file(dir + "/run/logs/world.log");
  }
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

// ------------------------------------------------- forgeries, with and without DDS Security
// Without security the run's secret (SWARM_RUN_SECRET, never on the wire)
// vouches for its writers and hellos; with it, DDS Security does. Either way
// no forgery is obeyed and the record equals the undisturbed run's.

/// Long enough for the copy and fault cases' intruder to find the world and forge while the run goes on
/// (it forges for up to 6 s, after its discovery): since the lockstep hand-over moved into Cyclone's
/// receive thread, 800,000 steps took 5.9 s (2026-12-24, load about 1), too short; 2,000,000 about 15 s.
const std::vector<std::string> kLongRun = {"run", "--robots", "10", "--steps", "2000000", "--seed", "5", "--quiet"};

const std::string& long_baseline() {
  static const std::string dir = [] {
    const auto d = fresh_dir("forgery-baseline");
    const auto r = run_swarm(with(kLongRun, {"--security", "off", "--out", d + "/run"}), 300.0);
    EXPECT_EQ(r.code, 0) << r.err;
    return d + "/run";
  }();
  return dir;
}

std::string on_off(bool secured) { return secured ? "on" : "off"; }

/// The intruder's configuration: the run's watcher's, without its credentials.
std::string outsider_xml(const std::string& run, bool secured) {
  const std::string xml = read_file(run + "/dds/watch.xml");
  return secured ? strip_security(xml) : xml;
}

int count_with(const std::vector<Event>& es, const std::string& kind, const std::string& text) {
  int n = 0;
  for (const auto& e : es) n += e.kind == kind && e.detail.find(text) != std::string::npos;
  return n;
}

void expect_whole_run(const std::string& run, const std::string& baseline) {
  const auto j = summary(run);
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["agents_exited_early"], 0);
  const auto es = events_of(run);
  EXPECT_TRUE(find(es, "robot_lost").empty());
  EXPECT_TRUE(find(es, "robot_hung").empty());
  EXPECT_TRUE(find(es, "fault_received").empty());
  for (const char* f : {"metrics.csv", "poses.csv"}) {
    EXPECT_EQ(read_file(run + "/" + f), read_file(baseline + "/" + f)) << f << " differs from the undisturbed run";
  }
  EXPECT_FALSE(read_file(run + "/metrics.csv").empty());
}

void print_counts(const std::string& name, const std::map<std::string, long>& counts, const std::string& run) {
  std::string line = name + ":";
  for (const auto& [k, v] : counts) line += " " + k + "=" + std::to_string(v);
  line += " rejected_messages=" + summary(run)["rejected_messages"].dump();
  std::cout << line << "\n";
}

class Forged : public ::testing::TestWithParam<bool> {};

TEST_P(Forged, DurableHellosWrittenBeforeTheAgentsHijackNoRobot) {
  const bool secured = GetParam();
  const auto dir = fresh_dir("forgery-hijack-" + on_off(secured));
  const std::string run = dir + "/run", hold = dir + "/hold", ready = dir + "/ready";
  std::ofstream(hold) << "";
  // Every agent waits before its hello until the rogue's hellos are in the world's reader.
  setenv("SWARM_TEST_BEFORE_HELLO", ("*:wait:" + hold).c_str(), 1);
  auto args = kRun;
  args.back() = on_off(secured);  // --security on|off
  const pid_t pid = start_swarm(with(args, {"--out", run}), dir);
  unsetenv("SWARM_TEST_BEFORE_HELLO");
  ASSERT_TRUE(eventually([&] { return fs::exists(run + "/dds/domain") && fs::exists(run + "/dds/watch.xml"); }, 60.0));
  std::map<std::string, long> counts;
  std::thread rogue([&] { counts = intrude(dir, run, outsider_xml(run, secured), 0, 8.0, "hijack 20 " + ready); });
  EXPECT_TRUE(eventually([&] { return fs::exists(ready); }, 30.0));
  fs::remove(hold);
  rogue.join();
  ASSERT_EQ(wait_swarm(pid, 300.0), 0) << read_file(dir + "/launcher.err");
  print_counts("hijack security " + on_off(secured), counts, run);
  EXPECT_EQ(counts.at("written"), 20);
  const auto es = events_of(run);
  EXPECT_EQ(count_with(es, "agent_joined", "host=rogue"), 0) << "no robot is the rogue's";
  EXPECT_EQ(static_cast<int>(find(es, "agent_joined").size()), 20);
  const nlohmann::json r = summary(run)["rejected_messages"];
  if (secured) {
    EXPECT_EQ(counts.at("matched"), 0) << "no reader of the run matched the rogue's hellos";
    EXPECT_EQ(r.value("swarm_hello", 0), 0);
  } else {
    EXPECT_GT(counts.at("matched"), 0) << "the world's reader had the rogue's hellos first";
    EXPECT_EQ(r.value("swarm_hello", 0), 20) << r.dump();
    EXPECT_EQ(count_with(es, "message_rejected", "did not vouch for"), 20);
  }
  expect_same_record(run);
  EXPECT_EQ(summary(run)["status"], "completed");
  EXPECT_TRUE(find(es, "robot_lost").empty());
}

TEST_P(Forged, ACopiedRunIdForgesNoOrderFrameOrSnapshot) {
  const bool secured = GetParam();
  const auto dir = fresh_dir("forgery-copy-" + on_off(secured));
  const std::string run = dir + "/run";
  const std::string& base = long_baseline();
  const pid_t pid = start_swarm(with(kLongRun, {"--security", on_off(secured), "--out", run}), dir);
  ASSERT_TRUE(eventually([&] { return fs::exists(run + "/progress"); }, 120.0));
  // Peered with the world, the monitor, robot 5's agent (whose frame reader it
  // targets) and the launcher (the process orders' reader: a forked agent holds
  // none of its sockets, an exec'd one inherited them, and with them its ports).
  const pid_t agent = robot_agent_pid(run, 5);
  ASSERT_GT(agent, 0);
  std::string xml = outsider_xml(run, secured), peers;
  for (int port : udp_ports_of(agent)) peers += "<Peer address=\"127.0.0.1:" + std::to_string(port) + "\"/>";
  for (int port : udp_ports_of(pid)) peers += "<Peer address=\"127.0.0.1:" + std::to_string(port) + "\"/>";
  xml.replace(xml.find("</Peers>"), 0, peers);
  const auto counts = intrude(dir, run, xml, 5, 6.0, "copy");
  const bool still_running = !fs::exists(run + "/summary.json");
  ASSERT_EQ(wait_swarm(pid, 300.0), 0) << read_file(dir + "/launcher.err");
  ASSERT_TRUE(still_running) << "the run ended before the intruder was done: lengthen kLongRun";
  print_counts("copied run id security " + on_off(secured), counts, run);
  const nlohmann::json r = summary(run)["rejected_messages"];
  const auto es = events_of(run);
  if (secured) {
    EXPECT_EQ(counts.at("copied"), 0) << "it discovered no writer of the run";
    EXPECT_EQ(counts.at("matched"), 0);
  } else {
    EXPECT_EQ(counts.at("copied"), 1) << "the run id is readable by anyone";
    EXPECT_GT(counts.at("matched"), 0) << "its forged writers reached the monitor, the launcher and robot 5";
    EXPECT_EQ(counts.at("written"), 6);
    EXPECT_GE(r.value("swarm_snapshot", 0), 1) << r.dump();
    EXPECT_EQ(r.value("swarm_process", 0), 4) << r.dump();
    EXPECT_GE(r.value("swarm_frame", 0), 1) << r.dump();
    for (const char* topic : {"swarm_snapshot:", "swarm_process:", "swarm_frame:"}) {
      EXPECT_GE(count_with(es, "foreign_writer", topic), 1) << topic << " writer not in events.csv";
    }
  }
  expect_whole_run(run, base);
  EXPECT_TRUE(processes_with(run + "/scenario.yaml").empty()) << "no process of the run is left";
}

TEST_P(Forged, AnUnmarkedFaultIsNotApplied) {
  const bool secured = GetParam();
  const auto dir = fresh_dir("forgery-fault-" + on_off(secured));
  const std::string run = dir + "/run";
  const std::string& base = long_baseline();
  const pid_t pid = start_swarm(with(kLongRun, {"--security", on_off(secured), "--out", run}), dir);
  ASSERT_TRUE(eventually([&] { return fs::exists(run + "/progress"); }, 120.0));
  const auto counts = intrude(dir, run, outsider_xml(run, secured), 1, 4.0, "fault");
  const bool still_running = !fs::exists(run + "/summary.json");
  ASSERT_EQ(wait_swarm(pid, 300.0), 0) << read_file(dir + "/launcher.err");
  ASSERT_TRUE(still_running) << "the run ended before the intruder was done: lengthen kLongRun";
  print_counts("unmarked fault security " + on_off(secured), counts, run);
  const nlohmann::json r = summary(run)["rejected_messages"];
  if (secured) {
    EXPECT_EQ(counts.at("matched"), 0);
  } else {
    EXPECT_GT(counts.at("matched"), 0) << "the world's fault reader matched it";
    EXPECT_EQ(counts.at("written"), 202);
    EXPECT_EQ(r.value("swarm_fault", 0), 202) << r.dump();
    EXPECT_EQ(count_with(events_of(run), "message_rejected", "swarm_fault:"), 20) << "the first 20, then counted";
  }
  expect_whole_run(run, base);
  EXPECT_TRUE(processes_with(run + "/scenario.yaml").empty()) << "no process of the run is left";
}

INSTANTIATE_TEST_SUITE_P(Security, Forged, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "SecurityOn" : "SecurityOff"; });

}  // namespace
}  // namespace swarm::test
