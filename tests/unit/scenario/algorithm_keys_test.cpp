// Unit tests of the algorithm-specific scenario keys (robot_agent/README.md "The algorithms"): algorithm
// names, group_betas, radial_preset / radial_betas / beta_matrix, speed_ratio,
// evolution.*: defaults, strict one-line errors, and the to_yaml round trip.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace swarm::scenario {
namespace {

Scenario from_set(const std::vector<std::string>& overrides) { return load(std::nullopt, overrides); }

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ScenarioError";
  return {};
}

void expect_error(const std::vector<std::string>& overrides, const std::vector<std::string>& parts) {
  const auto m = error_of([&] { from_set(overrides); });
  EXPECT_EQ(m.find('\n'), std::string::npos) << "not one line: " << m;
  for (const auto& p : parts) EXPECT_NE(m.find(p), std::string::npos) << "'" << p << "' missing from: " << m;
}

void expect_same_algorithm_keys(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.algorithm, b.algorithm);
  EXPECT_EQ(a.group_betas, b.group_betas);
  EXPECT_EQ(a.radial_preset, b.radial_preset);
  EXPECT_EQ(a.radial_betas, b.radial_betas);
  EXPECT_EQ(a.beta_matrix, b.beta_matrix);
  EXPECT_EQ(a.speed_ratio, b.speed_ratio);
  const auto &x = a.evolution, &y = b.evolution;
  EXPECT_EQ(x.genome, y.genome);
  EXPECT_EQ(x.tf_count, y.tf_count);
  EXPECT_EQ(x.promoter_threshold, y.promoter_threshold);
  EXPECT_EQ(x.max_genes, y.max_genes);
  EXPECT_EQ(x.expression_rate, y.expression_rate);
  EXPECT_EQ(x.decay, y.decay);
  EXPECT_EQ(x.diffusion_threshold, y.diffusion_threshold);
  EXPECT_EQ(x.diffusion_fraction, y.diffusion_fraction);
  EXPECT_EQ(x.switch_threshold, y.switch_threshold);
  EXPECT_EQ(x.speed_step, y.speed_step);
  EXPECT_EQ(x.speed_min, y.speed_min);
  EXPECT_EQ(x.speed_max, y.speed_max);
  EXPECT_EQ(x.beta_step, y.beta_step);
  EXPECT_EQ(x.beta_min, y.beta_min);
  EXPECT_EQ(x.beta_max, y.beta_max);
}

TEST(ScenarioAlgorithms, EveryNameOfTheFamilyLoads) {
  const std::vector<std::pair<std::string, Algorithm>> names = {
      {"basic", Algorithm::kBasic},       {"alpha", Algorithm::kAlpha},         {"beta", Algorithm::kBeta},
      {"localisation", Algorithm::kLocalisation}, {"taxis", Algorithm::kTaxis}, {"concentric", Algorithm::kConcentric},
      {"radial", Algorithm::kRadial},     {"axis", Algorithm::kAxis},           {"evolution", Algorithm::kEvolution}};
  for (const auto& [name, a] : names) {
    EXPECT_EQ(from_set({"algorithm=" + name}).algorithm, a) << name;
    EXPECT_EQ(to_string(a), name);
  }
  expect_error({"algorithm=localization"}, {"--set", "'algorithm'", "'localization'", "taxis"});
}

TEST(ScenarioAlgorithms, Defaults) {
  const Scenario s;
  EXPECT_EQ(s.group_betas, (std::vector<int>{7, 3, 1}));
  EXPECT_EQ(s.radial_preset, RadialPreset::kTopologyA);
  EXPECT_EQ(s.radial_betas, (std::array<int, 3>{7, 3, 1}));
  EXPECT_EQ(s.beta_matrix, (BetaMatrix{{{7, 3, 1}, {1, 7, 3}, {3, 1, 7}}}));
  EXPECT_EQ(s.speed_ratio, 10.0);
  EXPECT_TRUE(s.evolution.genome.empty());
  EXPECT_EQ(s.evolution.tf_count, 10);
  // Loading nothing gives the same.
  expect_same_algorithm_keys(from_set({}), s);
}

TEST(ScenarioAlgorithms, GroupBetas) {
  EXPECT_EQ(from_set({"group_betas=[7, 1]"}).group_betas, (std::vector<int>{7, 1}));
  EXPECT_EQ(from_set({"group_betas=[5]"}).group_betas, (std::vector<int>{5}));
  expect_error({"group_betas=[]"}, {"--set", "'group_betas'", "1 to 3"});
  expect_error({"group_betas=[7, 3, 1, 1]"}, {"'group_betas'", "7, 3, 1, 1"});
  expect_error({"group_betas=7"}, {"'group_betas'", "'7'"});
  expect_error({"group_betas=[7, -3]"}, {"'group_betas[1]'", "'-3'"});
  expect_error({"group_betas=[7, x]"}, {"'group_betas[1]'", "'x'"});
}

TEST(ScenarioAlgorithms, RadialPresetsBetasAndMatrix) {
  auto b = from_set({"radial_preset=topology_b"});
  EXPECT_EQ(b.radial_preset, RadialPreset::kTopologyB);
  EXPECT_EQ(b.beta_matrix, (BetaMatrix{{{7, 3, 1}, {3, 7, 3}, {1, 3, 7}}}));
  b = from_set({"radial_preset=topology_b", "radial_betas=[6, 2, 0]"});
  EXPECT_EQ(b.beta_matrix, (BetaMatrix{{{6, 2, 0}, {2, 6, 2}, {0, 2, 6}}}));
  const auto a = from_set({"radial_betas=[7, 5, 1]"});
  EXPECT_EQ(a.beta_matrix, (BetaMatrix{{{7, 5, 1}, {1, 7, 5}, {5, 1, 7}}}));
  // A matrix alone is a custom one.
  const auto c = from_set({"beta_matrix=[[1, 2, 3], [4, 5, 6], [7, 8, 9]]"});
  EXPECT_EQ(c.radial_preset, RadialPreset::kCustom);
  EXPECT_EQ(c.beta_matrix, (BetaMatrix{{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}}}));
  EXPECT_EQ(from_set({"radial_preset=custom", "beta_matrix=[[1, 2, 3], [4, 5, 6], [7, 8, 9]]"}).beta_matrix,
            c.beta_matrix);
  expect_error({"radial_preset=topology_c"}, {"'radial_preset'", "'topology_c'", "topology_a"});
  expect_error({"radial_preset=custom"}, {"'radial_preset'", "'custom'", "beta_matrix"});
  expect_error({"radial_preset=topology_a", "beta_matrix=[[1, 2, 3], [4, 5, 6], [7, 8, 9]]"},
               {"'beta_matrix'", "conflicts with radial_preset topology_a"});
  expect_error({"beta_matrix=[[1, 2, 3], [4, 5, 6]]"}, {"'beta_matrix'", "3 rows"});
  expect_error({"beta_matrix=[[1, 2, 3], [4, 5], [7, 8, 9]]"}, {"'beta_matrix[1]'", "'[4, 5]'"});
  expect_error({"beta_matrix=[[1, 2, 3], [4, 5, -6], [7, 8, 9]]"}, {"'beta_matrix[1][2]'", "'-6'"});
  expect_error({"radial_betas=[7, 3]"}, {"'radial_betas'", "own, preferred, other"});
}

TEST(ScenarioAlgorithms, SpeedRatio) {
  EXPECT_EQ(from_set({"speed_ratio=-10"}).speed_ratio, -10.0);
  EXPECT_EQ(from_set({"speed_ratio=0"}).speed_ratio, 0.0);
  EXPECT_EQ(from_set({"speed_ratio=2.5"}).speed_ratio, 2.5);
  expect_error({"speed_ratio=0.5"}, {"'speed_ratio'", "'0.5'", "|s| >= 1"});
  expect_error({"speed_ratio=fast"}, {"'speed_ratio'", "'fast'"});
}

TEST(ScenarioAlgorithms, EvolutionKeys) {
  const auto s = from_set({"evolution.genome=[1, 2, 100, 0]", "evolution.tf_count=12", "evolution.decay=0.02",
                           "evolution.beta_max=7"});
  EXPECT_EQ(s.evolution.genome, (std::vector<int>{1, 2, 100, 0}));
  EXPECT_EQ(s.evolution.tf_count, 12);
  EXPECT_EQ(s.evolution.decay, 0.02);
  EXPECT_EQ(s.evolution.beta_max, 7.0);
  expect_error({"evolution.genes=[1]"}, {"'evolution.genes'", "unknown key"});
  expect_error({"evolution.genome=[1, 101]"}, {"'evolution.genome[1]'", "'101'"});
  expect_error({"evolution.genome=abc"}, {"'evolution.genome'", "'abc'"});
  expect_error({"evolution.tf_count=5"}, {"'evolution.tf_count'", "'5'"});
  expect_error({"evolution.diffusion_fraction=1.5"}, {"'evolution.diffusion_fraction'", "'1.5'"});
  expect_error({"evolution.speed_min=0.8", "evolution.speed_max=0.5"}, {"'evolution.speed_min'", "'0.8'"});
  expect_error({"evolution.beta_min=5", "evolution.beta_max=2"}, {"'evolution.beta_min'", "'5'"});
  expect_error({"evolution=3"}, {"'evolution'", "expected a map"});
  expect_error({"algorithm=evolution", "speed=0.5", "evolution.speed_max=3"}, {"'evolution.speed_max'", "'3'"});
}

TEST(ScenarioAlgorithms, RoundTrip) {
  for (const std::vector<std::string>& sets : std::vector<std::vector<std::string>>{
           {},
           {"algorithm=concentric", "group_betas=[7, 2]"},
           {"algorithm=radial", "radial_preset=topology_b", "radial_betas=[7, 4, 1]"},
           {"algorithm=radial", "beta_matrix=[[1, 2, 3], [4, 5, 6], [7, 8, 9]]"},
           {"algorithm=axis", "speed_ratio=-12.5", "beacon.enabled=true"},
           {"algorithm=evolution", "evolution.genome=[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 99]",
            "evolution.expression_rate=0.3333333333333333", "evolution.switch_threshold=0.07",
            "evolution.speed_min=0.2", "evolution.beta_step=0.5"}}) {
    const Scenario s = from_set(sets);
    const std::string y = to_yaml(s);
    SCOPED_TRACE(y);
    const Scenario again = load_text(y, "roundtrip.yaml");
    expect_same_algorithm_keys(again, s);
    EXPECT_EQ(to_yaml(again), y);
  }
}

TEST(ScenarioAlgorithms, TheShippedScenariosLoadWithTheThesisValues) {
  const std::string dir = SWARM_SCENARIOS_DIR;
  auto file = [&](const char* name) { return load(dir + "/" + name, {}); };
  const auto loc = file("localisation.yaml");
  EXPECT_EQ(loc.algorithm, Algorithm::kLocalisation);
  EXPECT_EQ(loc.steps, 100000);
  for (const char* name : {"taxis.yaml", "taxis_gaps.yaml"}) {
    SCOPED_TRACE(name);
    const auto t = file(name);
    EXPECT_EQ(t.algorithm, Algorithm::kTaxis);
    EXPECT_EQ(t.robots, 20);
    EXPECT_EQ(t.beta, 2);
    EXPECT_EQ(t.steps, 1000000);
    EXPECT_EQ(t.sample_interval, 10000);
    EXPECT_TRUE(t.beacon.enabled);
    EXPECT_EQ(t.beacon.y, 1000.0);
    EXPECT_EQ(t.noise.message_loss, 0.02);
  }
  EXPECT_TRUE(file("taxis.yaml").obstacles.empty());
  EXPECT_EQ(file("taxis_gaps.yaml").obstacles.size(), 3u);
  const auto c = file("concentric.yaml");
  EXPECT_EQ(c.algorithm, Algorithm::kConcentric);
  EXPECT_EQ(c.group_betas, (std::vector<int>{7, 3, 1}));
  EXPECT_EQ(c.steps, 500000);
  EXPECT_EQ(c.sample_interval, 5000);
  const auto ra = file("radial_a.yaml"), rb = file("radial_b.yaml");
  EXPECT_EQ(ra.radial_preset, RadialPreset::kTopologyA);
  EXPECT_EQ(rb.radial_preset, RadialPreset::kTopologyB);
  EXPECT_EQ(rb.beta_matrix, Scenario::radial_matrix(RadialPreset::kTopologyB, {7, 3, 1}));
  const auto ax = file("axis.yaml");
  EXPECT_EQ(ax.algorithm, Algorithm::kAxis);
  EXPECT_EQ(ax.speed_ratio, 10.0);
  EXPECT_EQ(ax.beta, 2);
  EXPECT_EQ(ax.steps, 500000);
  EXPECT_TRUE(ax.beacon.enabled);
  // default.yaml lists every key at its default.
  expect_same_algorithm_keys(file("default.yaml"), Scenario{});
  EXPECT_EQ(file("default.yaml").answer_timeout, Scenario{}.answer_timeout);
  const auto ev = file("evolution.yaml");
  EXPECT_EQ(ev.algorithm, Algorithm::kEvolution);
  EXPECT_EQ(ev.evolution.genome.size(), 44u);
  EXPECT_FALSE(ev.beacon.enabled);
}

}  // namespace
}  // namespace swarm::scenario
