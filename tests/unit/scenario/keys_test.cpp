// Unit tests of the scenario's key table (deploy/scenario/keys.hpp): it agrees
// with the Scenario struct, with the reader and writer, with
// deploy/scenarios/default.yaml, and validate() checks a Scenario built in code.
#include "scenario/keys.hpp"
#include "scenario/key_access.hpp"
#include "scenario/scenario.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>
#include <string>

namespace swarm::scenario {
namespace {

std::string error_of(const std::vector<std::string>& overrides, const std::string& text = "") {
  try {
    (void)load_text(text, "t.yaml", overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

/// The default of a key as the writer shows it.
std::string default_text(const KeySpec& k) {
  switch (k.type) {
    case KeyType::kInt: return std::to_string(static_cast<long long>(k.def));
    case KeyType::kReal: return shortest(k.def);
    case KeyType::kBool: return k.def != 0.0 ? "true" : "false";
    case KeyType::kChoice: return choice_name(k, static_cast<int>(k.def));
    case KeyType::kList: return std::string(k.def_text);
  }
  return "";
}

TEST(ScenarioKeys, EveryScalarKeyHasAPlaceAndADoc) {
  for (const KeySpec& k : keys()) {
    SCOPED_TRACE(std::string(k.name));
    EXPECT_FALSE(k.doc.empty());
    if (k.type != KeyType::kList) {
      EXPECT_TRUE(has_binding(k.name));
    }
    if (k.type == KeyType::kChoice) {
      EXPECT_NE(choice_name(k, static_cast<int>(k.def)), "?");
    }
    if (k.type == KeyType::kInt || k.type == KeyType::kReal) {
      EXPECT_LE(k.lo, k.def);
      EXPECT_LE(k.def, k.hi);
    }
    if (!k.follows.empty()) {
      ASSERT_NE(find_key(k.follows), nullptr);
      EXPECT_EQ(find_key(k.follows)->def, k.def);
    }
  }
}

TEST(ScenarioKeys, TheStructsDefaultsAreTheTables) {
  const Scenario s;
  for (const KeySpec& k : keys()) {
    if (k.type == KeyType::kList) continue;
    SCOPED_TRACE(std::string(k.name));
    EXPECT_EQ(*scalar_text(k, s), default_text(k));
  }
  EXPECT_EQ(&defaults(), &defaults());
  EXPECT_EQ(to_yaml(defaults()), to_yaml(s));
}

TEST(ScenarioKeys, DefaultYamlListsEveryKeyAtItsDefault) {
  const std::string path = std::string(SWARM_SCENARIOS_DIR) + "/default.yaml";
  const YAML::Node root = YAML::LoadFile(path);
  for (const KeySpec& k : keys()) {
    SCOPED_TRACE(std::string(k.name));
    if (!k.follows.empty() || k.name == "beta_matrix") {
      // Follows another key / only with radial_preset custom: named in a comment.
      std::ifstream in(path);
      std::stringstream text;
      text << in.rdbuf();
      const auto dot = k.name.find('.');
      EXPECT_NE(text.str().find(std::string(dot == std::string_view::npos ? k.name : k.name.substr(dot + 1))),
                std::string::npos);
      continue;
    }
    const YAML::Node n = node_at(root, k.name);
    ASSERT_TRUE(n.IsDefined()) << "default.yaml does not list " << k.name;
    if (k.type == KeyType::kList) {
      YAML::Emitter e;
      e << YAML::Flow << n;
      EXPECT_EQ(std::string(e.c_str()), default_text(k));
    } else if (k.type == KeyType::kReal || k.type == KeyType::kInt) {
      EXPECT_EQ(n.as<double>(), k.def);
    } else {
      EXPECT_EQ(n.as<std::string>(), default_text(k));
    }
  }
  EXPECT_EQ(to_yaml(load(path, {})), to_yaml(Scenario{}));
}

TEST(ScenarioKeys, TheWriterWritesShortestRoundTripDoubles) {
  Scenario s;
  s.speed = 0.1;
  s.noise.level = 0.1 + 0.2;
  const std::string y = to_yaml(s);
  EXPECT_NE(y.find("speed: 0.1\n"), std::string::npos) << y;
  EXPECT_NE(y.find("level: 0.30000000000000004\n"), std::string::npos) << y;
  EXPECT_EQ(y.find("0.10000000000000001"), std::string::npos) << y;
  EXPECT_NE(y.find("comm_range: 40\n"), std::string::npos) << y;
  const Scenario back = load_text(y, "back.yaml");
  EXPECT_EQ(back.speed, s.speed);
  EXPECT_EQ(back.noise.level, s.noise.level);
  EXPECT_EQ(to_yaml(back), y);
  EXPECT_EQ(shortest(1e-5), "1e-05");
  EXPECT_EQ(shortest(-2.5), "-2.5");
}

TEST(ScenarioKeys, ReadingsAreReadWrittenAndChecked) {
  const Scenario s = load_text(
      "readings: {back_turn: random, spin_discards_decision: false, clock_perturbation_share: 0.25,\n"
      "           clock_perturbation_steps: 7, lost_after_rounds: 3}\n",
      "r.yaml");
  EXPECT_EQ(s.readings.back_turn, BackTurn::kRandom);
  EXPECT_FALSE(s.readings.spin_discards_decision);
  EXPECT_EQ(s.clock.probability, 0.25);
  EXPECT_EQ(s.clock.max_steps, 7);
  EXPECT_EQ(s.readings.lost_after_rounds, 3);
  const Scenario back = load_text(to_yaml(s), "back.yaml");
  EXPECT_EQ(to_yaml(back), to_yaml(s));
  EXPECT_NE(to_yaml(s).find("readings:\n"), std::string::npos);
  EXPECT_EQ(to_yaml(s).find("clock:"), std::string::npos) << "the older name is read, never written";

  EXPECT_EQ(error_of({"readings.back_turn=left"}),
            "t.yaml (with --set): key 'readings.back_turn': value 'left': expected ccw or random");
  EXPECT_EQ(error_of({"readings.lost_after_rounds=0"}),
            "t.yaml (with --set): key 'readings.lost_after_rounds': value '0': out of range [1, 1000]");
  EXPECT_EQ(error_of({"readings.spin_discards_decision=maybe"}),
            "t.yaml (with --set): key 'readings.spin_discards_decision': value 'maybe': expected true or false");
  EXPECT_EQ(error_of({"readings.clock_perturbation_steps=100"}),
            "t.yaml (with --set): key 'readings.clock_perturbation_steps': value '100': must be below cadence");
  EXPECT_EQ(error_of({"readings.timeout_steps=50"}),
            "t.yaml (with --set): key 'readings.timeout_steps': value '50': expected 0 or at least cadence (a neighbour "
            "heard once per cadence)");
  EXPECT_EQ(error_of({"readings.beta_count=twice"}),
            "t.yaml (with --set): key 'readings.beta_count': value 'twice': expected shared or shared_plus_one");
  {
    const Scenario r = load_text("", "r.yaml",
                                 {"readings.actuator_noise=per_manoeuvre", "readings.message_loss=per_broadcast",
                                  "readings.sensor_noise=false_positive", "readings.beta_count=shared_plus_one",
                                  "readings.shared_among=remaining", "readings.neighbour_map=persistent",
                                  "readings.random_turn=new_id", "readings.timeout_steps=150", "readings.spin=arc"});
    EXPECT_EQ(r.readings.actuator_noise, ActuatorNoise::kPerManoeuvre);
    EXPECT_EQ(r.readings.message_loss, MessageLoss::kPerBroadcast);
    EXPECT_EQ(r.readings.sensor_noise, SensorNoise::kFalsePositive);
    EXPECT_EQ(r.readings.beta_count, BetaCount::kSharedPlusOne);
    EXPECT_EQ(r.readings.shared_among, SharedAmong::kRemaining);
    EXPECT_EQ(r.readings.neighbour_map, NeighbourMap::kPersistent);
    EXPECT_EQ(r.readings.random_turn, RandomTurn::kNewId);
    EXPECT_EQ(r.readings.timeout_steps, 150);
    EXPECT_EQ(r.readings.spin, Spin::kArc);
    EXPECT_EQ(to_yaml(load_text(to_yaml(r), "back.yaml")), to_yaml(r));
  }
  EXPECT_EQ(error_of({"readings.nope=1"}), "t.yaml (with --set): key 'readings.nope': value '1': unknown key");
}

TEST(ScenarioKeys, TheOlderClockKeysStillRead) {
  const Scenario s = load_text("clock: {probability: 0.5, max_steps: 3}\n", "old.yaml");
  EXPECT_EQ(s.clock.probability, 0.5);
  EXPECT_EQ(s.clock.max_steps, 3);
  EXPECT_EQ(error_of({}, "clock: {probability: 0.5}\nreadings: {clock_perturbation_share: 0.2}\n"),
            "t.yaml: key 'clock.probability': value '0.5': an older name of readings.clock_perturbation_share, "
            "which is set too");
  EXPECT_EQ(error_of({}, "clock: {max_steps: 200}\n"),
            "t.yaml: key 'readings.clock_perturbation_steps': value '200': must be below cadence");
  EXPECT_EQ(error_of({}, "clock: {max_steps: -1}\n"), "t.yaml: key 'clock.max_steps': value '-1': out of range [0, 1000000]");
}

TEST(ScenarioKeys, ValidateChecksAScenarioBuiltInCode) {
  Scenario s;
  EXPECT_NO_THROW(validate(s));
  s.speed = 2.0;
  try {
    validate(s, "code");
    ADD_FAILURE() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), "code: key 'speed': value '2': out of range [0, 1]");
  }
  s = Scenario{};
  s.beta_matrix[0][0] = 9;  // not the preset's matrix, and the preset is not custom
  EXPECT_THROW(validate(s), ScenarioError);
  s.radial_preset = RadialPreset::kCustom;
  EXPECT_NO_THROW(validate(s));
  s = Scenario{};
  s.algorithm = static_cast<Algorithm>(42);
  try {
    validate(s);
    ADD_FAILURE() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'algorithm': value '?'"), std::string::npos) << e.what();
  }
  s = Scenario{};
  s.robots = 2;
  s.initial_poses = {InitialPose{}};
  EXPECT_THROW(validate(s), ScenarioError);
}

TEST(ScenarioKeys, EveryListKeyHasACodecThatWritesWhatItReads) {
  const Scenario s = load_text(
      "initial_poses: [[1, 2, 90], [3, 4, -45]]\nrobots: 2\nobstacles: [{disc: [0, 50, 5]}]\n"
      "group_betas: [5, 1]\nradial_betas: [9, 4, 2]\nevolution: {genome: [1, 2, 3]}\nagent_command: [robot_agent, -v]\n",
      "lists.yaml");
  for (const KeySpec& k : keys()) {
    if (k.type != KeyType::kList) continue;
    SCOPED_TRACE(std::string(k.name));
    const ListCodec& c = list_codec(k);
    ASSERT_NE(c.read, nullptr);
    ASSERT_NE(c.emit, nullptr);
    ASSERT_NE(c.check, nullptr);
    EXPECT_FALSE(c.check(s).has_value());
  }
  EXPECT_EQ(to_yaml(load_text(to_yaml(s), "back.yaml")), to_yaml(s));
  EXPECT_EQ(s.initial_poses.size(), 2u);
  EXPECT_EQ(s.beta_matrix, Scenario::radial_matrix(RadialPreset::kTopologyA, {9, 4, 2}));
  EXPECT_EQ(load_text("obstacles: thesis_gaps\n", "gaps.yaml").obstacles.size(), thesis_gaps().size());
}

TEST(ScenarioKeys, TheChoiceNamesAreTheRows) {
  // to_string and choice_text read the row whose member is of that enum.
  EXPECT_EQ(std::string(to_string(Algorithm::kEvolution)), "evolution");
  EXPECT_EQ(std::string(to_string(Algorithm::kBasic)), "basic");
  EXPECT_EQ(std::string(to_string(Mode::kRealtime)), "realtime");
  EXPECT_EQ(std::string(to_string(RadialPreset::kCustom)), "custom");
  EXPECT_EQ(std::string(to_string(MessageLoss::kPerBroadcast)), "per_broadcast");
  EXPECT_EQ(std::string(to_string(static_cast<Algorithm>(42))), "?");
  EXPECT_EQ(std::string(choice_text(typeid(int), 0)), "?");
  EXPECT_EQ(std::string(choice_text(typeid(Spin), 1)), "arc");
}

TEST(ScenarioKeys, TheDescriptionListsEveryKeyAsWritten) {
  const std::string json = keys_json();
  const std::string text = keys_text();
  for (const KeySpec& k : keys()) {
    SCOPED_TRACE(std::string(k.name));
    EXPECT_NE(json.find("{\"name\": \"" + std::string(k.name) + "\", "), std::string::npos);
    EXPECT_NE(text.find(std::string(k.name) + " ("), std::string::npos);
  }
  const std::string comm_range =
      "{\"name\": \"comm_range\", \"type\": \"real\", \"default\": \"40\", \"lo\": 0.001, \"hi\": 1e+06, ";
  EXPECT_NE(json.find(comm_range), std::string::npos) << json;
  EXPECT_NE(json.find("\"type\": \"choice\", \"default\": \"lockstep\", \"choices\": [\"lockstep\", \"realtime\"]"),
            std::string::npos);
  EXPECT_NE(json.find("\"name\": \"group_betas\", \"type\": \"list\", \"default\": \"[7, 3, 1]\""), std::string::npos);
  EXPECT_NE(json.find("\"follows\": \"noise.level\""), std::string::npos);
  EXPECT_NE(text.find("mode (choice, default lockstep, lockstep or realtime): "), std::string::npos) << text;
}

}  // namespace
}  // namespace swarm::scenario
