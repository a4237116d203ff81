// Faults on purpose, end to end: the scenario's fault timeline and `swarm fault`
// over real processes, real Cyclone DDS and real Box2D. Each fault kind must
// change what it should and nothing else; bad fault commands are rejected with
// one clear line while the run goes on.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "harness.hpp"

namespace swarm::test {
namespace {

namespace fs = std::filesystem;

struct Pose {
  double x = 0, y = 0;
  int degree = 0;
  bool alive = true;
};
/// poses.csv as step -> robot -> pose.
std::map<long long, std::map<int, Pose>> poses_of(const std::string& dir) {
  const auto csv = read_csv(dir + "/poses.csv");
  const int cs = csv.column("step"), cr = csv.column("robot"), cx = csv.column("x"), cy = csv.column("y"),
            cd = csv.column("degree"), ca = csv.column("alive");
  std::map<long long, std::map<int, Pose>> out;
  for (const auto& r : csv.rows) {
    Pose p;
    p.x = std::stod(r[static_cast<std::size_t>(cx)]);
    p.y = std::stod(r[static_cast<std::size_t>(cy)]);
    p.degree = std::stoi(r[static_cast<std::size_t>(cd)]);
    p.alive = r[static_cast<std::size_t>(ca)] == "1";
    out[std::stoll(r[static_cast<std::size_t>(cs)])][std::stoi(r[static_cast<std::size_t>(cr)])] = p;
  }
  return out;
}

/// Robots within radio range of robot i (centre to centre), optionally only those `same_side`.
template <class Same>
int in_range(const std::map<int, Pose>& ps, int i, double range, Same&& same_side) {
  int k = 0;
  for (const auto& [j, p] : ps) {
    if (j == i) continue;
    if (std::hypot(p.x - ps.at(i).x, p.y - ps.at(i).y) <= range && same_side(j)) ++k;
  }
  return k;
}

long pid_of(const std::vector<Event>& es, int robot, std::size_t nth = 0) {
  const auto joins = find(es, "agent_joined", robot);
  if (joins.size() <= nth) return 0;
  return std::stol(joins[nth].detail.substr(joins[nth].detail.find("pid=") + 4));
}

std::string status_of(const std::string& dir) {
  return nlohmann::json::parse(read_file(dir + "/summary.json")).value("status", "?");
}

/// A still swarm (speed 0, no noise): who hears whom is set by the faults alone.
std::vector<std::string> still(const std::string& out, int robots, long long steps, const std::string& faults) {
  return {"run", "--robots", std::to_string(robots), "--steps", std::to_string(steps), "--seed", "5",
          "--set", "speed=0", "--set", "noise.level=0", "--set", "sample_interval=100",
          "--set", "faults=" + faults, "--out", out, "--quiet"};
}

TEST(FaultTimeline, PartitionCutsExactlyTheCrossingLinksAndLossMatchesItsRate) {
  const auto dir = fresh_dir("faults_partition");
  // Sets {0..4} | {5..9} from 1500 to 4000; then i.i.d. loss of half the messages from 5000.
  const auto r = run_swarm(still(dir, 10, 9000,
                                 "[{at: 1500, duration: 2500, kind: partition, sets: ['0-4'], id: cut},"
                                 " {at: 5000, kind: loss, p: 0.5}]"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto es = events_of(dir);
  ASSERT_EQ(find(es, "fault_started").size(), 2u);
  EXPECT_EQ(find(es, "fault_started")[0].step, 1500);
  ASSERT_EQ(find(es, "fault_ended").size(), 1u);
  EXPECT_EQ(find(es, "fault_ended")[0].step, 4000);
  const double range = 40.0;
  auto side = [](int i) { return i < 5; };
  // Rounds last cadence +- the clock perturbation, so a robot now and then
  // misses a neighbour's broadcast in one round: compare shares, not counts.
  long long crossing_in_range = 0, cut_heard = 0, cut_could = 0, whole_heard = 0, whole_could = 0;
  long long lossy_heard = 0, lossy_could = 0;
  for (const auto& [step, ps] : poses_of(dir)) {
    ASSERT_EQ(ps.size(), 10u);
    // The degree reported at a step is the last completed round's: allow two rounds to settle.
    const bool cut = step >= 1800 && step <= 4000;
    const bool whole = (step >= 300 && step < 1500) || (step >= 4300 && step < 5000);
    const bool lossy = step >= 5300;
    for (const auto& [i, p] : ps) {
      const int own = in_range(ps, i, range, [&](int j) { return side(j) == side(i); });
      const int all = in_range(ps, i, range, [](int) { return true; });
      if (cut) {
        EXPECT_LE(p.degree, own) << "robot " << i << " at step " << step << " hears across the partition";
        crossing_in_range += all - own;
        cut_heard += p.degree;
        cut_could += own;
      } else if (whole) {
        EXPECT_LE(p.degree, all);
        whole_heard += p.degree;
        whole_could += all;
      } else if (lossy) {
        lossy_heard += p.degree;
        lossy_could += all;
      }
    }
  }
  EXPECT_GT(crossing_in_range, 0) << "the partition must have cut some link in range";
  ASSERT_GT(whole_could, 500);
  ASSERT_GT(lossy_could, 1000);
  const double base = static_cast<double>(whole_heard) / static_cast<double>(whole_could);
  EXPECT_GT(base, 0.9) << "without faults nearly every robot in range is heard every round";
  EXPECT_GT(static_cast<double>(cut_heard) / static_cast<double>(cut_could), 0.9) << "the own side is still heard";
  const double share = static_cast<double>(lossy_heard) / static_cast<double>(lossy_could) / base;
  EXPECT_NEAR(share, 0.5, 0.06) << "heard " << lossy_heard << " of " << lossy_could << " (base share " << base << ")";
}

TEST(FaultTimeline, DeliveredGraphSplitsUnderAPartitionWhileTheRangeGraphStaysWhole) {
  const auto dir = fresh_dir("faults_delivered");
  // A still swarm, cut by a line through its centroid from 1000 to 2500.
  const auto r = run_swarm(still(dir, 10, 3500, "[{at: 1000, duration: 1500, kind: partition, line: {angle: 90}, id: cut}]"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto m = read_csv(dir + "/metrics.csv");
  const int cs = m.column("step"), cc = m.column("components"), cd = m.column("delivered_components"),
            ce = m.column("delivered_edge_connectivity"), cl = m.column("edge_connectivity");
  ASSERT_GE(cd, 0) << "metrics.csv has no delivered_components column";
  ASSERT_GE(ce, 0) << "metrics.csv has no delivered_edge_connectivity column";
  int before = 0, during = 0, after = 0;
  for (const auto& row : m.rows) {
    const long long step = std::stoll(row[static_cast<std::size_t>(cs)]);
    const int range_parts = std::stoi(row[static_cast<std::size_t>(cc)]);
    const int parts = std::stoi(row[static_cast<std::size_t>(cd)]);
    const int lambda = std::stoi(row[static_cast<std::size_t>(ce)]);
    EXPECT_EQ(range_parts, 1) << "the range graph of a still swarm stays whole (step " << step << ")";
    // A round (cadence + clock perturbation, 110 steps) after a change, the delivered graph shows it.
    if (step >= 200 && step < 1000) {
      ++before;
      EXPECT_EQ(parts, 1) << "step " << step;
      EXPECT_GE(lambda, 1) << "step " << step;
      EXPECT_LE(lambda, std::stoi(row[static_cast<std::size_t>(cl)])) << "delivered edges are range edges, step " << step;
    } else if (step >= 1200 && step < 2500) {
      ++during;
      EXPECT_GE(parts, 2) << "the partition is in force at step " << step;
      EXPECT_EQ(lambda, 0) << "step " << step;
    } else if (step >= 2700) {
      ++after;
      EXPECT_EQ(parts, 1) << "healed at step " << step;
    }
  }
  EXPECT_EQ(before, 8);
  EXPECT_EQ(during, 13);
  EXPECT_EQ(after, 9);
  // poses.csv: each robot's delivered component; the two sides differ while the cut holds.
  const auto p = read_csv(dir + "/poses.csv");
  const int ps = p.column("step"), pc = p.column("delivered_component");
  ASSERT_GE(pc, 0) << "poses.csv has no delivered_component column";
  std::map<long long, std::set<int>> labels;
  for (const auto& row : p.rows) labels[std::stoll(row[static_cast<std::size_t>(ps)])].insert(std::stoi(row[static_cast<std::size_t>(pc)]));
  EXPECT_GE(labels.at(2000).size(), 2u);
  EXPECT_EQ(labels.at(3000).size(), 1u);
}

TEST(FaultTimeline, BurstyLossKeepsItsMeanRate) {
  const auto dir = fresh_dir("faults_bursty");
  const auto r = run_swarm(still(dir, 10, 12000, "[{at: 3000, kind: loss, model: bursty, rate: 0.2, burst: 4}]"));
  ASSERT_EQ(r.code, 0) << r.err;
  long long heard[2] = {0, 0}, could[2] = {0, 0};
  for (const auto& [step, ps] : poses_of(dir)) {
    if (step < 300 || (step >= 3000 && step < 3300)) continue;
    const int k = step >= 3300 ? 1 : 0;
    for (const auto& [i, p] : ps) {
      heard[k] += p.degree;
      could[k] += in_range(ps, i, 40.0, [](int) { return true; });
    }
  }
  ASSERT_GT(could[0], 500);
  ASSERT_GT(could[1], 1000);
  const double base = static_cast<double>(heard[0]) / static_cast<double>(could[0]);
  const double share = static_cast<double>(heard[1]) / static_cast<double>(could[1]) / base;
  EXPECT_NEAR(share, 0.8, 0.07) << heard[1] << " of " << could[1] << " (base share " << base << ")";
}

TEST(ProcessFaults, KilledAgentIsGoneThenRestartedWithTheSameIdAndTheRecordRepeats) {
  const auto dir = fresh_dir("faults_kill");
  const std::vector<std::string> common = {"run", "--robots", "8", "--steps", "9000", "--seed", "11",
                                           "--set", "sample_interval=500",
                                           "--set", "faults=[{at: 2000, duration: 3000, kind: kill, robot: 3}]",
                                           "--quiet"};
  auto a = common, b = common;
  a.insert(a.end(), {"--out", dir + "/a"});
  b.insert(b.end(), {"--out", dir + "/b"});
  const auto ra = run_swarm(a);
  ASSERT_EQ(ra.code, 0) << ra.err;
  const auto es = events_of(dir + "/a");
  ASSERT_EQ(find(es, "robot_lost", 3).size(), 1u);
  EXPECT_EQ(find(es, "robot_lost", 3)[0].step, 2000);
  ASSERT_EQ(find(es, "robot_back", 3).size(), 1u);
  EXPECT_EQ(find(es, "robot_back", 3)[0].step, 5000) << "lockstep waits for the fresh process";
  const auto joins = find(es, "agent_joined", 3);
  ASSERT_EQ(joins.size(), 2u) << "the first process and the restarted one";
  EXPECT_NE(joins[0].detail, joins[1].detail) << "a fresh process (another pid)";
  EXPECT_TRUE(find(es, "robot_lost", -2).size() == 1u) << "no other robot lost";
  for (const auto& [step, ps] : poses_of(dir + "/a")) {
    const bool dead = step >= 2000 && step < 5000;  // killed as step 2000 begins, back as 5000 does
    EXPECT_EQ(ps.at(3).alive, !dead) << "robot 3 at step " << step;
    for (const auto& [i, p] : ps) {
      if (i != 3) {
        EXPECT_TRUE(p.alive) << "robot " << i << " at " << step;
      }
    }
  }
  const auto metrics = read_csv(dir + "/a/metrics.csv");
  const int alive = metrics.column("alive");
  for (const auto& row : metrics.rows) {
    const long long step = std::stoll(row[0]);
    EXPECT_EQ(row[static_cast<std::size_t>(alive)], (step >= 2000 && step < 5000) ? "7" : "8") << "at " << step;
  }
  // The same seed and timeline give the same record, restart included.
  const auto rb = run_swarm(b);
  ASSERT_EQ(rb.code, 0) << rb.err;
  EXPECT_EQ(read_file(dir + "/a/metrics.csv"), read_file(dir + "/b/metrics.csv"));
  EXPECT_EQ(read_file(dir + "/a/poses.csv"), read_file(dir + "/b/poses.csv"));
}

TEST(ProcessFaults, FrozenAgentIsStoppedAndThawedWithoutBeingLost) {
  const auto dir = fresh_dir("faults_freeze");
  const auto r = run_swarm({"run", "--robots", "6", "--steps", "30000", "--seed", "4", "--set", "sample_interval=1000",
                            "--set", "faults=[{at: 1000, duration: 20000, kind: freeze, robot: 2}]", "--out", dir,
                            "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto es = events_of(dir);
  ASSERT_EQ(find(es, "robot_frozen", 2).size(), 1u);
  EXPECT_EQ(find(es, "robot_frozen", 2)[0].step, 1000);
  ASSERT_EQ(find(es, "robot_thawed", 2).size(), 1u);
  EXPECT_EQ(find(es, "robot_thawed", 2)[0].step, 21000);
  EXPECT_TRUE(find(es, "robot_lost").empty()) << "a frozen robot is not a lost one";
  const std::string log = read_file(dir + "/logs/launcher.log");
  EXPECT_NE(log.find("froze robot 2"), std::string::npos) << log;
  EXPECT_NE(log.find("thawed robot 2"), std::string::npos) << log;
  EXPECT_EQ(status_of(dir), "completed");
}

TEST(ProcessFaults, RealtimeDeadAgentIsNoticedWithinAboutALeaseAndItsBodyStops) {
  const auto dir = fresh_dir("faults_rt_dead");
  const auto run = dir + "/run";
  const pid_t launcher = start_swarm({"run", "--robots", "6", "--steps", "1500", "--mode", "realtime", "--seed", "8",
                                      "--set", "sample_interval=50", "--out", run}, dir);
  ASSERT_TRUE(eventually([&] { return pid_of(events_of(run), 3) > 0; }, 60.0));
  long long at_kill = 0;
  ASSERT_TRUE(eventually([&] {
    std::ifstream in(run + "/progress");
    return (in >> at_kill) && at_kill > 300;
  }, 60.0));
  // Killed from outside the emulator: only the participant lease (1 s) tells the world.
  ASSERT_EQ(kill(static_cast<pid_t>(pid_of(events_of(run), 3)), SIGKILL), 0);
  ASSERT_EQ(wait_swarm(launcher, 120.0), 0) << read_file(dir + "/launcher.err");
  const auto lost = find(events_of(run), "robot_lost", 3);
  ASSERT_EQ(lost.size(), 1u);
  // 100 steps a second: the lease plus the world's polling, well under two seconds.
  EXPECT_LE(lost[0].step - at_kill, 200) << "killed near step " << at_kill << ", lost at " << lost[0].step;
  std::optional<Pose> rest;
  for (const auto& [step, ps] : poses_of(run)) {
    if (step <= lost[0].step) continue;
    EXPECT_FALSE(ps.at(3).alive);
    if (!rest) rest = ps.at(3);
    EXPECT_DOUBLE_EQ(ps.at(3).x, rest->x) << "robot 3's body moved after its loss, at " << step;
    EXPECT_DOUBLE_EQ(ps.at(3).y, rest->y);
  }
  EXPECT_TRUE(rest) << "no sample after the loss";
  EXPECT_EQ(status_of(run), "completed");
}

TEST(ProcessFaults, RealtimeAgentSilentForLongerThanItsLeaseIsNotCountedAliveUntilItIsBack) {
  const auto dir = fresh_dir("faults_rt_silent");
  const auto run = dir + "/run";
  const pid_t launcher = start_swarm({"run", "--robots", "6", "--steps", "2500", "--mode", "realtime", "--seed", "8",
                                      "--set", "sample_interval=50", "--out", run}, dir);
  ASSERT_TRUE(eventually([&] { return pid_of(events_of(run), 2) > 0; }, 60.0));
  const auto agent = static_cast<pid_t>(pid_of(events_of(run), 2));
  ASSERT_TRUE(eventually([&] {
    std::ifstream in(run + "/progress");
    long long step = 0;
    return (in >> step) && step > 300;
  }, 60.0));
  // Stopped from outside (no fault, nothing excuses it): after about its 1 s lease it is lost.
  ASSERT_EQ(kill(agent, SIGSTOP), 0);
  const bool seen_lost = eventually([&] { return !find(events_of(run), "robot_lost", 2).empty(); }, 20.0);
  ASSERT_EQ(kill(agent, SIGCONT), 0);
  ASSERT_TRUE(seen_lost) << "robot 2 still counted alive while its process was stopped";
  ASSERT_EQ(wait_swarm(launcher, 120.0), 0) << read_file(dir + "/launcher.err");
  const auto lost = find(events_of(run), "robot_lost", 2);
  const auto back = find(events_of(run), "robot_back", 2);
  ASSERT_EQ(lost.size(), 1u);
  ASSERT_EQ(back.size(), 1u) << "the same process came back";
  EXPECT_GT(back[0].step, lost[0].step);
  bool dead_sample = false;
  for (const auto& [step, ps] : poses_of(run)) {
    if (step > lost[0].step && step < back[0].step) dead_sample = dead_sample || !ps.at(2).alive;
  }
  EXPECT_TRUE(dead_sample) << "no sample shows robot 2 not alive between its loss and its return";
  EXPECT_EQ(status_of(run), "completed");
}

TEST(FaultTimeline, EveryOtherKindRunsAndIsRecorded) {
  const auto dir = fresh_dir("faults_kinds");
  const auto r = run_swarm(
      {"run", "--robots", "8", "--steps", "8000", "--seed", "2", "--set", "sample_interval=1000", "--set",
       "faults=[{at: 500, duration: 1000, kind: range, robots: '0-3', factor: 0.5},"
       " {at: 600, duration: 1000, kind: range, noise: 0.3, lobes: 2, amplitude: 0.3},"
       " {at: 700, duration: 2000, kind: delay, steps: 20, jitter: 30, duplicate: 0.2, reorder: true},"
       " {at: 800, kind: ir, robot: 1, stuck: on, id: ir1}, {at: 900, kind: light, robots: all},"
       " {at: 1000, duration: 3000, kind: wheel, robot: 4, side: left, factor: 0.5},"
       " {at: 1100, kind: partition, line: {angle: 90}}, {at: 1200, kind: partition, region: {radius: 15}},"
       " {at: 3000, kind: heal}, {at: 3500, kind: clear, target: ir1}, {at: 3600, kind: clear, target: light},"
       " {at: 4000, kind: loss, p: 1, links: [[0, 1]], directed: true}]",
       "--out", dir, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto es = events_of(dir);
  std::set<std::string> started;
  for (const auto& e : find(es, "fault_started")) started.insert(e.detail.substr(0, e.detail.find(' ')));
  for (const char* id : {"id=range-0", "id=range-1", "id=delay-2", "id=ir1", "id=light-4", "id=wheel-5",
                         "id=partition-6", "id=partition-7", "id=heal-8", "id=clear-9", "id=clear-10", "id=loss-11"}) {
    EXPECT_TRUE(started.count(id)) << id << " never started";
  }
  // Ended: the timed ones, the healed partitions and the cleared ones.
  std::set<std::string> ended;
  for (const auto& e : find(es, "fault_ended")) ended.insert(e.detail.substr(0, e.detail.find(' ')));
  for (const char* id : {"id=range-0", "id=range-1", "id=delay-2", "id=wheel-5", "id=partition-6", "id=partition-7",
                         "id=ir1", "id=light-4"}) {
    EXPECT_TRUE(ended.count(id)) << id << " never ended";
  }
  EXPECT_FALSE(ended.count("id=loss-11")) << "no duration, never cleared: runs to the end";
  EXPECT_EQ(status_of(dir), "completed");
}

TEST(FaultTimeline, BadEntryIsRejectedBeforeAnythingStarts) {
  const auto dir = fresh_dir("faults_bad");
  const auto r = run_swarm({"run", "--robots", "4", "--set", "faults=[{at: 5, kind: meteor}]", "--out", dir});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("key 'faults[0].kind': value 'meteor': unknown fault kind"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(processes_with(dir).empty());
}

/// Runs `swarm fault` and returns its result.
Result fault(const std::string& dir, const std::vector<std::string>& words) {
  std::vector<std::string> args = {"fault", dir};
  args.insert(args.end(), words.begin(), words.end());
  return run_swarm(args, 30.0);
}

char state_of(long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = all.rfind(')');
  return close == std::string::npos || close + 2 >= all.size() ? '?' : all[close + 2];
}

TEST(LiveFaults, AcceptedRejectedAndCarriedOutWhileTheRunGoesOn) {
  const auto dir = fresh_dir("faults_live");
  const auto run = dir + "/run";
  const pid_t launcher = start_swarm({"run", "--robots", "6", "--steps", "2500", "--mode", "realtime", "--seed", "3",
                                      "--set", "sample_interval=100", "--out", run}, dir);
  ASSERT_TRUE(eventually([&] { return pid_of(events_of(run), 1) > 0 && pid_of(events_of(run), 2) > 0; }, 60.0));
  ASSERT_TRUE(eventually([&] {
    std::ifstream in(run + "/progress");
    long long step = 0;
    return (in >> step) && step > 100;
  }, 60.0));
  // Bad commands: caught here, or by the world, with one line each; the run goes on.
  const auto bad = fault(run, {"meteor"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("swarm fault: key 'fault.kind': value 'meteor': unknown fault kind"), std::string::npos) << bad.err;
  const auto past = fault(run, {"{at: 1, kind: loss, p: 0.5}"});
  EXPECT_EQ(past.code, 2);
  EXPECT_NE(past.err.find("key 'fault.at': value '1': that step has passed"), std::string::npos) << past.err;
  const auto range = fault(run, {"kill", "robot=9"});
  EXPECT_EQ(range.code, 2);
  EXPECT_NE(range.err.find("value '9': out of range [0, 5]"), std::string::npos) << range.err;

  // Freeze robot 1 for 300 steps (3 s): its process is stopped, then runs again.
  const long frozen = pid_of(events_of(run), 1);
  const auto fz = fault(run, {"freeze", "robot=1", "duration=300"});
  ASSERT_EQ(fz.code, 0) << fz.err;
  EXPECT_NE(fz.out.find("accepted"), std::string::npos) << fz.out;
  EXPECT_TRUE(eventually([&] { return state_of(frozen) == 'T'; }, 3.0)) << "robot 1's agent was not stopped";
  EXPECT_TRUE(eventually([&] { return state_of(frozen) != 'T'; }, 10.0)) << "robot 1's agent was not thawed";

  // Kill robot 2: its process ends; restart it: a fresh process with the same id.
  const long victim = pid_of(events_of(run), 2);
  const auto k = fault(run, {"kill", "robot=2"});
  ASSERT_EQ(k.code, 0) << k.err;
  EXPECT_TRUE(eventually([&] { return kill(static_cast<pid_t>(victim), 0) != 0 || state_of(victim) == 'Z'; }, 5.0));
  const auto rs = fault(run, {"restart", "robot=2"});
  ASSERT_EQ(rs.code, 0) << rs.err;
  EXPECT_TRUE(eventually([&] { return pid_of(events_of(run), 2, 1) > 0; }, 20.0)) << "no fresh agent for robot 2";

  ASSERT_EQ(wait_swarm(launcher, 120.0), 0) << read_file(dir + "/launcher.err");
  const auto es = events_of(run);
  EXPECT_EQ(find(es, "fault_rejected").size(), 1u) << "the world's own verdict on the past step";
  EXPECT_EQ(find(es, "robot_frozen", 1).size(), 1u);
  EXPECT_EQ(find(es, "robot_thawed", 1).size(), 1u);
  ASSERT_EQ(find(es, "robot_lost", 2).size(), 1u);
  ASSERT_EQ(find(es, "robot_back", 2).size(), 1u);
  EXPECT_TRUE(find(es, "robot_lost", 1).empty()) << "frozen is not lost";
  const long long lost_at = find(es, "robot_lost", 2)[0].step, back_at = find(es, "robot_back", 2)[0].step;
  EXPECT_LT(lost_at, back_at);
  // Robot 2 is absent from the record between its death and its return, present after.
  for (const auto& [step, ps] : poses_of(run)) {
    if (step > lost_at + 1 && step < back_at) {
      EXPECT_FALSE(ps.at(2).alive) << "at " << step;
    } else if (step > back_at + 1) {
      EXPECT_TRUE(ps.at(2).alive) << "at " << step;
    }
  }
  EXPECT_EQ(status_of(run), "completed");
  // The run is over: swarm fault says so.
  const auto late = fault(run, {"loss", "p=0.1"});
  EXPECT_EQ(late.code, 1);
  EXPECT_NE(late.err.find("the run has ended"), std::string::npos) << late.err;
}

}  // namespace
}  // namespace swarm::test
