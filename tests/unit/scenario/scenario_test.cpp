// Unit tests of the scenario: defaults, noise resolution, --set overrides,
// the YAML round trip and the errors users see (deploy/scenario/scenario.hpp).
#include "scenario/scenario.hpp"

#include <gtest/gtest.h>

#include "common/numbers.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <unistd.h>
#include <vector>

namespace swarm::scenario {
namespace {

Scenario from_set(const std::vector<std::string>& overrides) { return load(std::nullopt, overrides); }

/// Field-by-field equality (Scenario has no operator==).
void expect_same(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.robots, b.robots);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.step_ms, b.step_ms);
  EXPECT_EQ(a.time_scale, b.time_scale);
  EXPECT_EQ(a.answer_timeout, b.answer_timeout);
  EXPECT_EQ(a.algorithm, b.algorithm);
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.beta, b.beta);
  EXPECT_EQ(a.cadence, b.cadence);
  EXPECT_EQ(a.comm_range, b.comm_range);
  EXPECT_EQ(a.ir_range, b.ir_range);
  EXPECT_EQ(a.body_radius, b.body_radius);
  EXPECT_EQ(a.speed, b.speed);
  EXPECT_EQ(a.turn_rate_deg, b.turn_rate_deg);
  EXPECT_EQ(a.reverse_steps, b.reverse_steps);
  EXPECT_EQ(a.coherence_cadences, b.coherence_cadences);
  EXPECT_EQ(a.sample_interval, b.sample_interval);
  EXPECT_EQ(a.check_interval, b.check_interval);
  EXPECT_EQ(a.pose_interval, b.pose_interval);
  EXPECT_EQ(a.start_radius, b.start_radius);
  EXPECT_EQ(a.wake_every_step, b.wake_every_step);
  EXPECT_EQ(a.noise.level, b.noise.level);
  EXPECT_EQ(a.noise.message_loss, b.noise.message_loss);
  EXPECT_EQ(a.noise.ir, b.noise.ir);
  EXPECT_EQ(a.noise.light, b.noise.light);
  EXPECT_EQ(a.noise.actuator, b.noise.actuator);
  EXPECT_EQ(a.clock.probability, b.clock.probability);
  EXPECT_EQ(a.clock.max_steps, b.clock.max_steps);
  ASSERT_EQ(a.initial_poses.size(), b.initial_poses.size());
  for (std::size_t i = 0; i < a.initial_poses.size(); ++i) {
    EXPECT_EQ(a.initial_poses[i].x, b.initial_poses[i].x) << i;
    EXPECT_EQ(a.initial_poses[i].y, b.initial_poses[i].y) << i;
    // Headings are written in degrees: a conversion there and back may cost an ulp.
    EXPECT_DOUBLE_EQ(a.initial_poses[i].theta_rad, b.initial_poses[i].theta_rad) << i;
  }
  EXPECT_EQ(a.beacon.enabled, b.beacon.enabled);
  EXPECT_EQ(a.beacon.x, b.beacon.x);
  EXPECT_EQ(a.beacon.y, b.beacon.y);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    const auto& oa = a.obstacles[i];
    const auto& ob = b.obstacles[i];
    EXPECT_EQ(oa.kind, ob.kind) << i;
    EXPECT_EQ(oa.centre, ob.centre) << i;
    EXPECT_EQ(oa.radius, ob.radius) << i;
    EXPECT_EQ(oa.vertices, ob.vertices) << i;
  }
}

/// Runs `f`, expects a ScenarioError, returns its message.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected a ScenarioError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected a ScenarioError, nothing was thrown";
  return {};
}

void expect_one_line_naming(const std::string& message, const std::vector<std::string>& parts) {
  EXPECT_FALSE(message.empty());
  EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
  for (const auto& p : parts) {
    EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' missing from: " << message;
  }
}

/// A scratch file, removed at the end of the scope.
class TempFile {
 public:
  explicit TempFile(const std::string& name, const std::string& text)
      : path_(std::filesystem::temp_directory_path() /
              ("scenario_test_" + std::to_string(::getpid()) + "_" + name)) {
    std::ofstream out(path_);
    out << text;
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

// ---------------------------------------------------------------- defaults

void expect_spec_defaults(const Scenario& s) {
  EXPECT_EQ(s.robots, 20);
  EXPECT_EQ(s.steps, 100000);
  EXPECT_EQ(s.algorithm, Algorithm::kBeta);
  EXPECT_EQ(s.alpha, 6);
  EXPECT_EQ(s.beta, 2);
  EXPECT_EQ(s.cadence, 100);
  EXPECT_EQ(s.coherence_steps(), 1000);
  EXPECT_DOUBLE_EQ(s.comm_range, 40.0);
  EXPECT_DOUBLE_EQ(s.ir_range, 8.0);
  EXPECT_DOUBLE_EQ(s.body_radius, 2.0);
  EXPECT_DOUBLE_EQ(s.speed, 0.01);
  EXPECT_DOUBLE_EQ(s.turn_rate_deg, 1.0);
  EXPECT_NEAR(s.turn_rate_rad(), kPi / 180.0, 1e-15);
  EXPECT_EQ(s.reverse_steps, 50);
  EXPECT_EQ(s.sample_interval, 1000);
  EXPECT_DOUBLE_EQ(s.step_ms, 10.0);
  EXPECT_DOUBLE_EQ(s.noise.level, 0.02);
  EXPECT_DOUBLE_EQ(s.noise.message_loss, 0.02);
  EXPECT_DOUBLE_EQ(s.noise.light, 0.02);
  EXPECT_DOUBLE_EQ(s.noise.actuator, 0.02);
  EXPECT_DOUBLE_EQ(s.noise.ir, 0.0);
  EXPECT_TRUE(s.initial_poses.empty());
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_FALSE(s.beacon.enabled);
  EXPECT_DOUBLE_EQ(s.beacon.y, 1000.0);
}

TEST(ScenarioDefaults, EqualSpecValues) {
  SCOPED_TRACE("struct defaults");
  expect_spec_defaults(Scenario{});
}

TEST(ScenarioDefaults, LoadedFromNothingOrAnEmptyFileEqualSpecValues) {
  {
    SCOPED_TRACE("no file");
    expect_spec_defaults(load(std::nullopt, {}));
  }
  {
    SCOPED_TRACE("empty text");
    expect_spec_defaults(load_text("", "empty.yaml"));
  }
  {
    SCOPED_TRACE("empty file");
    TempFile f("empty.yaml", "");
    expect_spec_defaults(load(f.path(), {}));
  }
}

// ---------------------------------------------------------------- noise

TEST(ScenarioNoise, LevelSetsLossLightActuatorButNotIr) {
  const Scenario s = load_text("noise:\n  level: 0.07\n", "n.yaml");
  EXPECT_DOUBLE_EQ(s.noise.level, 0.07);
  EXPECT_DOUBLE_EQ(s.noise.message_loss, 0.07);
  EXPECT_DOUBLE_EQ(s.noise.light, 0.07);
  EXPECT_DOUBLE_EQ(s.noise.actuator, 0.07);
  EXPECT_DOUBLE_EQ(s.noise.ir, 0.0);
  // The same with --set.
  const Scenario t = from_set({"noise.level=0.05"});
  EXPECT_DOUBLE_EQ(t.noise.message_loss, 0.05);
  EXPECT_DOUBLE_EQ(t.noise.light, 0.05);
  EXPECT_DOUBLE_EQ(t.noise.actuator, 0.05);
  EXPECT_DOUBLE_EQ(t.noise.ir, 0.0);
  // Level 0 turns everything off.
  const Scenario z = from_set({"noise.level=0"});
  EXPECT_EQ(z.noise.message_loss, 0.0);
  EXPECT_EQ(z.noise.light, 0.0);
  EXPECT_EQ(z.noise.actuator, 0.0);
  EXPECT_EQ(z.noise.ir, 0.0);
}

TEST(ScenarioNoise, SpecificSourceOverridesTheLevel) {
  const Scenario s = load_text("noise:\n  level: 0.08\n  message_loss: 0.02\n  ir: 0.01\n", "n.yaml");
  EXPECT_DOUBLE_EQ(s.noise.message_loss, 0.02);
  EXPECT_DOUBLE_EQ(s.noise.ir, 0.01);
  EXPECT_DOUBLE_EQ(s.noise.light, 0.08);
  EXPECT_DOUBLE_EQ(s.noise.actuator, 0.08);
  // A source given alone keeps the others at the default level.
  const Scenario t = from_set({"noise.actuator=0.1"});
  EXPECT_DOUBLE_EQ(t.noise.actuator, 0.1);
  EXPECT_DOUBLE_EQ(t.noise.message_loss, 0.02);
  EXPECT_DOUBLE_EQ(t.noise.light, 0.02);
  EXPECT_DOUBLE_EQ(t.noise.ir, 0.0);
  // Order of the keys does not matter: a file's source survives a --set level.
  const Scenario u = load_text("noise:\n  light: 0.03\n", "n.yaml", {"noise.level=0.09"});
  EXPECT_DOUBLE_EQ(u.noise.light, 0.03);
  EXPECT_DOUBLE_EQ(u.noise.message_loss, 0.09);
  EXPECT_DOUBLE_EQ(u.noise.actuator, 0.09);
}

TEST(ScenarioPoses, PoseIntervalFollowsTheCheckIntervalUnlessSet) {
  EXPECT_EQ(load_text("", "p.yaml").pose_interval, 100);
  EXPECT_EQ(load_text("check_interval: 500\n", "p.yaml").pose_interval, 500);
  EXPECT_EQ(load_text("", "p.yaml", {"check_interval=250"}).pose_interval, 250);
  EXPECT_EQ(load_text("check_interval: 50\npose_interval: 200\n", "p.yaml").pose_interval, 200);
  // A multiple of sample_interval also has snapshots.
  EXPECT_EQ(load_text("check_interval: 300\nsample_interval: 1000\npose_interval: 2000\n", "p.yaml").pose_interval, 2000);
  const auto e = error_of([] { load_text("pose_interval: 150\n", "p.yaml"); });
  expect_one_line_naming(e, {"p.yaml", "pose_interval", "multiple of check_interval"});
}

// ---------------------------------------------------------------- overrides

TEST(ScenarioOverrides, DottedKeysWithYamlValues) {
  const Scenario s = from_set({"beta=5", "noise.message_loss=0.1", "beacon.enabled=true", "robots=2",
                               "initial_poses=[[0,0,0],[10,0,90]]", "algorithm=alpha", "mode=realtime",
                               "beacon.y=500.5", "clock.max_steps=0"});
  EXPECT_EQ(s.beta, 5);
  EXPECT_DOUBLE_EQ(s.noise.message_loss, 0.1);
  EXPECT_DOUBLE_EQ(s.noise.light, 0.02);
  EXPECT_TRUE(s.beacon.enabled);
  EXPECT_DOUBLE_EQ(s.beacon.y, 500.5);
  EXPECT_EQ(s.robots, 2);
  EXPECT_EQ(s.algorithm, Algorithm::kAlpha);
  EXPECT_EQ(s.mode, Mode::kRealtime);
  EXPECT_EQ(s.clock.max_steps, 0);
  ASSERT_EQ(s.initial_poses.size(), 2u);
  EXPECT_DOUBLE_EQ(s.initial_poses[0].x, 0.0);
  EXPECT_DOUBLE_EQ(s.initial_poses[0].y, 0.0);
  EXPECT_DOUBLE_EQ(s.initial_poses[0].theta_rad, 0.0);
  EXPECT_DOUBLE_EQ(s.initial_poses[1].x, 10.0);
  EXPECT_DOUBLE_EQ(s.initial_poses[1].y, 0.0);
  EXPECT_NEAR(s.initial_poses[1].theta_rad, kPi / 2.0, 1e-15);
  // Untouched keys keep their defaults.
  EXPECT_EQ(s.cadence, 100);
  EXPECT_DOUBLE_EQ(s.beacon.x, 0.0);
}

TEST(ScenarioOverrides, OverridesWinOverTheFile) {
  TempFile f("base.yaml", "robots: 7\nbeta: 1\nnoise:\n  level: 0.04\n");
  const Scenario s = load(f.path(), {"beta=3", "noise.ir=0.02"});
  EXPECT_EQ(s.robots, 7);
  EXPECT_EQ(s.beta, 3);
  EXPECT_DOUBLE_EQ(s.noise.message_loss, 0.04);
  EXPECT_DOUBLE_EQ(s.noise.ir, 0.02);
  // A later override of the same key wins.
  EXPECT_EQ(from_set({"beta=3", "beta=4"}).beta, 4);
}

// ---------------------------------------------------------------- round trip

TEST(ScenarioYaml, RoundTripGivesAnEqualScenario) {
  {
    SCOPED_TRACE("defaults");
    const Scenario s;
    expect_same(load_text(to_yaml(s), "roundtrip.yaml"), s);
  }
  {
    SCOPED_TRACE("everything changed");
    const Scenario s = load_text(
        "robots: 3\nsteps: 12345\nseed: 987654321\nmode: realtime\nstep_ms: 2.5\ntime_scale: 3\nanswer_timeout: 4.5\n"
        "algorithm: alpha\nalpha: 4\nbeta: 7\ncadence: 150\ncomm_range: 33.3\nir_range: 6.1\n"
        "body_radius: 1.5\nspeed: 0.013\nturn_rate: 1.7\nreverse_steps: 31\ncoherence_cadences: 12\n"
        "sample_interval: 500\ncheck_interval: 50\nstart_radius: 21.25\nwake_every_step: true\n"
        "noise: {level: 0.03, message_loss: 0.011, ir: 0.004}\n"
        "clock: {probability: 0.25, max_steps: 7}\n"
        "initial_poses: [[0.1, 0.2, 33.3], [-10, 5.5, -170], [3, 4, 720]]\n"
        "beacon: {enabled: true, x: -20.5, y: 800}\n"
        "obstacles: [{disc: [1, 2, 3.5]}, {polygon: [[0, 0], [4, 0], [4, 3], [0, 3]]}]\n",
        "full.yaml");
    ASSERT_EQ(s.obstacles.size(), 2u);
    const std::string y = to_yaml(s);
    expect_same(load_text(y, "roundtrip.yaml"), s);
  }
  {
    SCOPED_TRACE("a plain struct with awkward doubles");
    Scenario s;
    s.speed = 0.1 + 0.2;
    s.comm_range = 40.0 / 3.0;
    s.noise.level = 1.0 / 7.0;
    s.noise.message_loss = 0.0;
    s.noise.ir = 1e-5;
    s.noise.light = 0.3;
    s.noise.actuator = 0.0;
    s.robots = 1;
    s.initial_poses = {InitialPose{1.0 / 3.0, -2.0 / 7.0, 1.234567}};
    s.obstacles = load_text("obstacles: thesis_gaps", "gaps").obstacles;
    expect_same(load_text(to_yaml(s), "roundtrip.yaml"), s);
  }
}

// ---------------------------------------------------------------- errors

TEST(ScenarioErrors, UnknownKey) {
  const auto m = error_of([] { from_set({"robtos=3"}); });
  expect_one_line_naming(m, {"--set", "robtos", "3"});
  const auto n = error_of([] { from_set({"noise.lvl=0.1"}); });
  expect_one_line_naming(n, {"--set", "noise.lvl", "0.1"});
  const auto f = error_of([] { load_text("robots: 3\ncolour: red\n", "my.yaml"); });
  expect_one_line_naming(f, {"my.yaml", "colour", "red"});
}

TEST(ScenarioErrors, WrongType) {
  expect_one_line_naming(error_of([] { from_set({"robots=abc"}); }), {"--set", "'robots'", "'abc'"});
  expect_one_line_naming(error_of([] { from_set({"speed=fast"}); }), {"--set", "'speed'", "'fast'"});
  expect_one_line_naming(error_of([] { from_set({"beacon.enabled=maybe"}); }),
                         {"--set", "beacon.enabled", "maybe"});
  expect_one_line_naming(error_of([] { from_set({"robots=[1,2]"}); }), {"--set", "robots"});
  expect_one_line_naming(error_of([] { from_set({"robots=2.5"}); }), {"--set", "robots", "2.5"});
}

TEST(ScenarioErrors, NegativeAndAbsurdValues) {
  expect_one_line_naming(error_of([] { from_set({"beta=-1"}); }), {"--set", "'beta'", "'-1'"});
  expect_one_line_naming(error_of([] { from_set({"robots=100000"}); }), {"--set", "'robots'", "'100000'"});
  expect_one_line_naming(error_of([] { from_set({"robots=0"}); }), {"--set", "'robots'", "'0'"});
  expect_one_line_naming(error_of([] { from_set({"noise.level=1.5"}); }), {"--set", "noise.level", "1.5"});
  expect_one_line_naming(error_of([] { from_set({"cadence=-100"}); }), {"--set", "cadence", "-100"});
  expect_one_line_naming(error_of([] { from_set({"speed=-0.01"}); }), {"--set", "speed", "-0.01"});
  expect_one_line_naming(error_of([] { from_set({"comm_range=.nan"}); }), {"--set", "comm_range"});
  expect_one_line_naming(error_of([] { from_set({"answer_timeout=0"}); }), {"--set", "'answer_timeout'", "'0'"});
  expect_one_line_naming(error_of([] { from_set({"answer_timeout=soon"}); }), {"--set", "answer_timeout", "soon"});
}

TEST(ScenarioErrors, UnknownModeAndAlgorithm) {
  expect_one_line_naming(error_of([] { from_set({"mode=fast"}); }), {"--set", "'mode'", "'fast'"});
  expect_one_line_naming(error_of([] { load_text("mode: warp\n", "modes.yaml"); }), {"modes.yaml", "mode", "warp"});
  expect_one_line_naming(error_of([] { from_set({"algorithm=gamma"}); }), {"--set", "algorithm", "gamma"});
}

TEST(ScenarioErrors, InitialPosesCountMismatch) {
  const auto m = error_of([] { from_set({"initial_poses=[[0,0,0]]"}); });
  expect_one_line_naming(m, {"--set", "initial_poses", "0, 0, 0"});
  const auto n = error_of([] { from_set({"robots=3", "initial_poses=[[0,0,0],[10,0,90]]"}); });
  expect_one_line_naming(n, {"--set", "initial_poses", "10, 0, 90"});
  // A malformed pose.
  const auto p = error_of([] { from_set({"robots=1", "initial_poses=[[0,0]]"}); });
  expect_one_line_naming(p, {"--set", "initial_poses"});
}

TEST(ScenarioErrors, ErrorsInAFileNameTheFile) {
  TempFile f("bad_robots.yaml", "robots: abc\n");
  expect_one_line_naming(error_of([&] { load(f.path(), {}); }), {f.path(), "'robots'", "'abc'"});
  TempFile g("bad_yaml.yaml", "robots: [1, 2\n");
  expect_one_line_naming(error_of([&] { load(g.path(), {}); }), {g.path()});
}

// Bug (reported, not fixed here): a multi-line scalar value is copied verbatim
// into the message (describe() in scenario.cpp returns n.Scalar()), so what()
// spans several lines, against the header's "what() is one line", e.g.
// "f.yaml: key 'robots': value 'abc\ndef\n': expected an integer".
TEST(ScenarioErrors, MultiLineValueStillGivesOneLineMessage) {
  expect_one_line_naming(error_of([] { load_text("robots: |\n  abc\n  def\n", "f.yaml"); }), {"f.yaml", "robots"});
  expect_one_line_naming(error_of([] { load_text("mode: \"fast\\nslow\"\n", "f.yaml"); }), {"f.yaml", "mode"});
}

TEST(ScenarioErrors, MissingFile) {
  const std::string path = "/nonexistent/dir/no_such_scenario.yaml";
  const auto m = error_of([&] { load(path, {}); });
  expect_one_line_naming(m, {path});
}

// ---------------------------------------------------------------- obstacles

TEST(ScenarioObstacles, ThesisGapsLayout) {
  for (const Scenario& s : {load_text("obstacles: thesis_gaps\n", "gaps.yaml"), from_set({"obstacles=thesis_gaps"})}) {
    ASSERT_EQ(s.obstacles.size(), 3u);
    const double xs[] = {-160.0, 0.0, 160.0};
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(s.obstacles[i].kind, Obstacle::Kind::kDisc);
      EXPECT_DOUBLE_EQ(s.obstacles[i].radius, 40.0);
      EXPECT_DOUBLE_EQ(s.obstacles[i].centre.x(), xs[i]);
      EXPECT_DOUBLE_EQ(s.obstacles[i].centre.y(), 150.0);
    }
    // 80 units apart edge to edge.
    EXPECT_DOUBLE_EQ(s.obstacles[1].centre.x() - s.obstacles[0].centre.x() - 2 * 40.0, 80.0);
  }
  expect_one_line_naming(error_of([] { from_set({"obstacles=thesis_walls"}); }),
                         {"--set", "obstacles", "thesis_walls"});
}

}  // namespace
}  // namespace swarm::scenario
