// Unit tests of the algorithm family beyond beta (robot_agent/README.md "The algorithms"): localisation,
// taxis, concentric, radial, axis, evolution. Each algorithm's decisions on
// hand-made neighbour lists, the evolution mechanism on hand-made genomes, and
// the time contract (waking only at announced events == waking every step) for
// every algorithm, with random light readings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "robot_agent/core/controller.hpp"
#include "fixtures.hpp"
#include "robot_agent/core/evolution.hpp"

namespace swarm::agent {
namespace {

using scenario::Algorithm;
using test::nlist;
using test::params;
using test::steady;

Message msg(int sender, std::vector<int> neighbours = {}, std::uint32_t flags = 0) {
  Message m;
  m.sender = sender;
  m.neighbours = std::move(neighbours);
  m.flags = flags;
  return m;
}

RoundContext ctx_of(int self, std::set<int> red = {}) {
  RoundContext c;
  c.self = self;
  c.red = std::move(red);
  return c;
}

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

void expect_on_simplex(const std::vector<double>& tf, const char* where) {
  ASSERT_FALSE(tf.empty()) << where;
  for (double v : tf) {
    EXPECT_GE(v, 0.0) << where;
    EXPECT_LE(v, 1.0 + 1e-12) << where;
  }
  EXPECT_NEAR(sum(tf), 1.0, 1e-9) << where;
}

/// A controller called at every step with given sensors and messages.
struct Driver {
  Driver(ControllerParams p, int id, std::uint64_t seed = 1) : c(id, p, seed) {}
  const Decision& tick(bool lit = false, std::vector<Message> heard = {}) {
    Observation o;
    o.step = now++;
    o.lit = lit;
    o.heard = std::move(heard);
    last = c.step(o);
    return last;
  }
  /// Ticks until a broadcast (messages delivered at the first tick).
  const Decision& round(std::vector<Message> heard = {}, bool lit = false) {
    tick(lit, std::move(heard));
    for (int i = 0; i < 100000 && !last.broadcast; ++i) tick(lit);
    return last;
  }
  Controller c;
  std::int64_t now = 0;
  Decision last;
};

// ---------------------------------------------------------------- taxis: the red rule

TEST(ReactTaxis, LosingARedNeighbourIsAlwaysBackEvenWhenShared) {
  for (Algorithm a : {Algorithm::kTaxis, Algorithm::kAxis, Algorithm::kEvolution}) {
    SCOPED_TRACE(scenario::to_string(a));
    auto p = params(a);
    p.beta = 2;
    // Lost 9, still heard by 1, 2, 3: nShared = 3 > beta.
    const auto cur = nlist({msg(1, {9}), msg(2, {9, 1}), msg(3, {9, 2})});
    EXPECT_EQ(react(p, cur, {1, 2, 3, 9}, 4, ctx_of(0)), Reaction::kNone) << "9 not red: beta's rule";
    EXPECT_EQ(react(p, cur, {1, 2, 3, 9}, 4, ctx_of(0, {9})), Reaction::kBack) << "9 was red";
    // A red neighbour that is still heard triggers nothing.
    EXPECT_EQ(react(p, cur, {1, 2, 3, 9}, 4, ctx_of(0, {1, 2})), Reaction::kNone);
    // Red neighbour lost among rising degree: BACK wins over RANDOM.
    const auto cur2 = nlist({msg(1, {9}), msg(2, {9}), msg(3, {9}), msg(4), msg(5)});
    EXPECT_EQ(react(p, cur2, {1, 2, 3, 9}, 4, ctx_of(0)), Reaction::kRandom);
    EXPECT_EQ(react(p, cur2, {1, 2, 3, 9}, 4, ctx_of(0, {9})), Reaction::kBack);
  }
  // Plain beta ignores red.
  auto p = params(Algorithm::kBeta);
  const auto cur = nlist({msg(1, {9}), msg(2, {9, 1}), msg(3, {9, 2})});
  EXPECT_EQ(react(p, cur, {1, 2, 3, 9}, 4, ctx_of(0, {9})), Reaction::kNone);
}

TEST(ControllerTaxis, RedWhileLitInStatusAndFlagsAndTheLightWakes) {
  Driver d(steady(Algorithm::kTaxis), 4);
  d.tick(false);
  EXPECT_FALSE(d.c.status().red);
  EXPECT_TRUE(d.last.wake_mask & kWakeLight);
  d.tick(true);
  EXPECT_TRUE(d.c.status().red);
  const auto& lit_round = d.round({}, true);
  ASSERT_TRUE(lit_round.broadcast);
  EXPECT_EQ(lit_round.broadcast->flags & kFlagRed, kFlagRed);
  const auto& dark_round = d.round({}, false);
  ASSERT_TRUE(dark_round.broadcast);
  EXPECT_EQ(dark_round.broadcast->flags & kFlagRed, 0u);
  EXPECT_FALSE(d.c.status().red);
  // Beta has nothing to do with light: it does not ask to be woken by it, and is never red.
  Driver b(steady(Algorithm::kBeta), 4);
  b.tick(true);
  EXPECT_FALSE(b.last.wake_mask & kWakeLight);
  EXPECT_FALSE(b.c.status().red);
  EXPECT_EQ(b.round({}, true).broadcast->flags, 0u);
}

TEST(ControllerTaxis, LosingARedNeighbourThroughRealRoundsGivesBack) {
  // Robot 0 hears 1, 2, 3, 9 for two rounds (9 is red), then 9 vanishes while
  // 1, 2, 3 still list it: shared by 3 > beta = 2, yet BACK because 9 was red.
  for (bool red9 : {false, true}) {
    Driver d(steady(Algorithm::kTaxis), 0, 3);
    d.round();
    const std::uint32_t f9 = red9 ? kFlagRed : 0u;
    const std::vector<Message> all = {msg(1, {9}), msg(2, {9}), msg(3, {9}), msg(9, {1, 2, 3}, f9)};
    d.round(all);
    d.round(all);
    d.round(all);
    EXPECT_EQ(d.c.status().state, State::kForward);
    d.round({msg(1, {9}), msg(2, {9}), msg(3, {9})});
    EXPECT_EQ(d.c.status().state, red9 ? State::kBack : State::kForward) << "red9 " << red9;
  }
}

// ---------------------------------------------------------------- axis: speed ratio

TEST(ControllerAxis, SpeedRatioSlowsRedOrTheOthers) {
  struct Case {
    double ratio;
    bool lit;
    double factor;
  };
  for (const Case& k : {Case{10, true, 0.1}, Case{10, false, 1.0}, Case{-10, true, 1.0}, Case{-10, false, 0.1},
                        Case{0, true, 1.0}, Case{0, false, 1.0}, Case{-4, false, 0.25}}) {
    auto p = steady(Algorithm::kAxis);
    p.speed_ratio = k.ratio;
    Driver d(p, 1);
    d.tick(k.lit);
    ASSERT_EQ(d.last.wheels.kind, MotionKind::kForward);
    EXPECT_DOUBLE_EQ(d.last.wheels.left, p.speed * k.factor) << "ratio " << k.ratio << " lit " << k.lit;
    EXPECT_DOUBLE_EQ(d.last.wheels.right, p.speed * k.factor);
    EXPECT_TRUE(d.last.wake_mask & kWakeLight);
    EXPECT_EQ(d.c.status().red, k.lit);
  }
  // Taxis has no speed difference.
  Driver t(steady(Algorithm::kTaxis), 1);
  t.tick(true);
  EXPECT_DOUBLE_EQ(t.last.wheels.left, 0.01);
}

// ---------------------------------------------------------------- concentric

TEST(ReactConcentric, BetaDependsOnTheRobotsGroup) {
  auto p = params(Algorithm::kConcentric);
  p.group_betas = {7, 3, 1};
  // Lost 9 shared by two neighbours: BACK when own beta >= 2.
  const auto cur = nlist({msg(1, {9}), msg(2, {9}), msg(4)});
  const std::set<int> old = {1, 2, 4, 9};
  EXPECT_EQ(group_of(p, 0), 0);
  EXPECT_EQ(group_of(p, 4), 1);
  EXPECT_EQ(group_of(p, 5), 2);
  EXPECT_EQ(react(p, cur, old, 4, ctx_of(0)), Reaction::kBack);   // group 0, beta 7
  EXPECT_EQ(react(p, cur, old, 4, ctx_of(4)), Reaction::kBack);   // group 1, beta 3
  EXPECT_EQ(react(p, cur, old, 4, ctx_of(5)), Reaction::kNone);   // group 2, beta 1
  EXPECT_DOUBLE_EQ(beta_for(p, ctx_of(3), 9), 7.0);
  EXPECT_DOUBLE_EQ(beta_for(p, ctx_of(7), 9), 3.0);
  EXPECT_DOUBLE_EQ(beta_for(p, ctx_of(8), 9), 1.0);
  // Shared by 4: only group 0 (beta 7) reacts.
  const auto cur4 = nlist({msg(1, {9}), msg(2, {9}), msg(4, {9}), msg(5, {9})});
  EXPECT_EQ(react(p, cur4, {1, 2, 4, 5, 9}, 5, ctx_of(6)), Reaction::kBack);
  EXPECT_EQ(react(p, cur4, {1, 2, 4, 5, 9}, 5, ctx_of(7)), Reaction::kNone);
}

TEST(ReactConcentric, TwoValuesMeanOneThirdAtTheFirstTwoThirdsAtTheSecond) {
  auto p = params(Algorithm::kConcentric);
  p.group_betas = {7, 1};
  int first = 0;
  for (int id = 0; id < 60; ++id) {
    const int g = group_of(p, id);
    EXPECT_EQ(g, id % 3 == 0 ? 0 : 1) << id;
    EXPECT_DOUBLE_EQ(beta_for(p, ctx_of(id), 99), g == 0 ? 7.0 : 1.0) << id;
    first += g == 0;
  }
  EXPECT_EQ(first, 20);
  p.group_betas = {4};
  EXPECT_EQ(group_of(p, 5), 0);
  EXPECT_DOUBLE_EQ(beta_for(p, ctx_of(5), 1), 4.0);
  // The status carries the group and its beta.
  p.group_betas = {7, 3, 1};
  Controller c(5, p, 1);
  EXPECT_EQ(c.status().group, 2);
  EXPECT_DOUBLE_EQ(c.status().beta, 1.0);
  // Other algorithms report group 0.
  EXPECT_EQ(group_of(params(Algorithm::kBeta), 5), 0);
}

// ---------------------------------------------------------------- radial

TEST(ReactRadial, BetaDependsOnTheLostRobotsGroupThroughTheMatrix) {
  using scenario::RadialPreset;
  const auto a = scenario::Scenario::radial_matrix(RadialPreset::kTopologyA, {7, 3, 1});
  // A: each group prefers the next, cyclically.
  EXPECT_EQ(a, (scenario::BetaMatrix{{{7, 3, 1}, {1, 7, 3}, {3, 1, 7}}}));
  const auto b = scenario::Scenario::radial_matrix(RadialPreset::kTopologyB, {7, 4, 1});
  // B: chain 0 - 1 - 2, group 1 preferred by 0 and 2.
  EXPECT_EQ(b, (scenario::BetaMatrix{{{7, 4, 1}, {4, 7, 4}, {1, 4, 7}}}));

  auto p = params(Algorithm::kRadial);
  p.beta_matrix = {{{7, 3, 1}, {1, 7, 3}, {3, 1, 7}}};
  // Robot 3 (group 0). Lost robot shared by 2 neighbours: BACK if matrix entry >= 2.
  auto lost = [&](int self, int gone) {
    const auto cur = nlist({msg(10, {gone}), msg(11, {gone}), msg(12)});
    return react(p, cur, {10, 11, 12, gone}, 4, ctx_of(self));
  };
  EXPECT_EQ(lost(3, 6), Reaction::kBack);  // [0][0] = 7
  EXPECT_EQ(lost(3, 7), Reaction::kBack);  // [0][1] = 3
  EXPECT_EQ(lost(3, 8), Reaction::kNone);  // [0][2] = 1
  EXPECT_EQ(lost(4, 6), Reaction::kNone);  // [1][0] = 1
  EXPECT_EQ(lost(4, 8), Reaction::kBack);  // [1][2] = 3
  EXPECT_EQ(lost(5, 6), Reaction::kBack);  // [2][0] = 3
  EXPECT_EQ(lost(5, 7), Reaction::kNone);  // [2][1] = 1
  for (int self = 0; self < 3; ++self) {
    for (int gone = 0; gone < 3; ++gone) {
      EXPECT_DOUBLE_EQ(beta_for(p, ctx_of(self + 30), gone + 60), p.beta_matrix[self][gone]);
    }
  }
  // A custom, asymmetric matrix: row = own group, column = the lost robot's.
  p.beta_matrix = {{{0, 1, 2}, {3, 4, 5}, {6, 7, 8}}};
  EXPECT_DOUBLE_EQ(beta_for(p, ctx_of(1), 2), 5.0);
  EXPECT_DOUBLE_EQ(beta_for(p, ctx_of(2), 1), 7.0);
  Controller c(4, p, 1);
  EXPECT_EQ(c.status().group, 1);
  EXPECT_DOUBLE_EQ(c.status().beta, 4.0);
}

// ---------------------------------------------------------------- localisation

TEST(Localisation, LabelsFromDegrees) {
  // Own degree 3; neighbours' degrees 2, 3, 1: insider (>= all), not outsider.
  auto l = localise(3, nlist({msg(1, {0, 2}), msg(2, {0, 1, 3}), msg(3, {0})}));
  EXPECT_TRUE(l.insider);
  EXPECT_FALSE(l.outsider);
  // Own degree 1; neighbour has 4: outsider.
  l = localise(1, nlist({msg(1, {0, 2, 3, 4})}));
  EXPECT_FALSE(l.insider);
  EXPECT_TRUE(l.outsider);
  // In between: neither.
  l = localise(2, nlist({msg(1, {0}), msg(2, {0, 1, 3, 4})}));
  EXPECT_FALSE(l.insider);
  EXPECT_FALSE(l.outsider);
  // All equal: both (>= and <= every neighbour's).
  l = localise(2, nlist({msg(1, {0, 2}), msg(2, {0, 1})}));
  EXPECT_TRUE(l.insider);
  EXPECT_TRUE(l.outsider);
  // Nobody heard: neither.
  l = localise(0, {});
  EXPECT_FALSE(l.insider);
  EXPECT_FALSE(l.outsider);
}

TEST(Localisation, TheControllerLabelsItselfEachRoundAndMovesAsBeta) {
  Driver d(steady(Algorithm::kLocalisation), 0, 2);
  d.round();
  d.round({msg(1, {0, 2, 5, 6}), msg(2, {0, 1, 7, 8})});  // degree 2 < 4, 4
  EXPECT_TRUE(d.c.status().outsider);
  EXPECT_FALSE(d.c.status().insider);
  d.round({msg(1, {0}), msg(2, {0}), msg(3, {0, 4})});  // degree 3 >= 1, 1, 2
  EXPECT_TRUE(d.c.status().insider);
  EXPECT_FALSE(d.c.status().outsider);
  EXPECT_DOUBLE_EQ(d.c.status().beta, 2.0);
  // Motion is beta's: the same reaction as beta on the same lists.
  const auto cur = nlist({msg(1, {9}), msg(2, {9})});
  EXPECT_EQ(react(params(Algorithm::kLocalisation), cur, {1, 2, 9}, 3),
            react(params(Algorithm::kBeta), cur, {1, 2, 9}, 3));
  // Beta does not label.
  Driver b(steady(Algorithm::kBeta), 0, 2);
  b.round();
  b.round({msg(1, {0}), msg(2, {0})});
  EXPECT_FALSE(b.c.status().insider);
  EXPECT_FALSE(b.c.status().outsider);
}

// ---------------------------------------------------------------- evolution: mechanism

scenario::Evolution evo_params() {
  scenario::Evolution e = scenario::defaults().evolution;  // the defaults: 10 TFs, promoter < 10
  return e;
}

/// One gene: promoter 0, then the 10 bases.
std::vector<int> gene(int r1, int r2, int b3, int b4, int l1, int h1, int l2, int h2, int out, int amount) {
  return {0, r1, r2, b3, b4, l1, h1, l2, h2, out, amount};
}

TEST(Evolution, GenomeParsingFindsGenesByPromoter) {
  auto e = evo_params();
  std::vector<int> g = {50, 60, 70};  // no promoter
  EXPECT_TRUE(evo::parse(g, e).empty());
  g = {50};
  const auto g1 = gene(16, 3, 2, 1, 20, 5, 0, 100, 22, 80);
  g.insert(g.end(), g1.begin(), g1.end());
  g.push_back(99);
  const auto g2 = gene(0, 1, 1, 0, 0, 100, 0, 100, 4, 30);
  g.insert(g.end(), g2.begin(), g2.end());
  g.insert(g.end(), {3, 1, 2, 3});  // a promoter without its 10 bases: ignored
  const auto genes = evo::parse(g, e);
  ASSERT_EQ(genes.size(), 2u);
  EXPECT_EQ(genes[0].reg1, 6);    // 16 mod 10
  EXPECT_EQ(genes[0].reg2, 3);
  EXPECT_EQ(genes[0].canalysing, 0);  // 2 mod 2
  EXPECT_TRUE(genes[0].canal_value);  // (2 / 2) mod 2
  EXPECT_TRUE(genes[0].canal_output);  // 1 mod 2
  EXPECT_FALSE(genes[0].negate_other);
  EXPECT_DOUBLE_EQ(genes[0].lo1, 0.05);  // the interval is [min, max] / 100
  EXPECT_DOUBLE_EQ(genes[0].hi1, 0.20);
  EXPECT_EQ(genes[0].out, 2);  // 22 mod 10
  EXPECT_DOUBLE_EQ(genes[0].amount, 0.8 * e.expression_rate);
  EXPECT_EQ(genes[1].out, 4);
  EXPECT_EQ(genes[1].canalysing, 1);
  // Bases below the threshold inside a gene do not start another gene.
  EXPECT_EQ(evo::parse(gene(0, 0, 0, 0, 0, 0, 0, 0, 0, 0), e).size(), 1u);
  // max_genes caps the count; a higher threshold finds more promoters.
  e.max_genes = 1;
  EXPECT_EQ(evo::parse(g, e).size(), 1u);
}

TEST(Evolution, CanalysingFunctions) {
  evo::Gene g;
  auto table = [&](int b3, int b4) {
    g.canalysing = b3 % 2;
    g.canal_value = (b3 / 2) % 2 != 0;
    g.canal_output = b4 % 2 != 0;
    g.negate_other = (b4 / 2) % 2 != 0;
    int t = 0;
    for (int x1 = 0; x1 < 2; ++x1) {
      for (int x2 = 0; x2 < 2; ++x2) t |= (evo::function(g, x1 != 0, x2 != 0) ? 1 : 0) << (x1 * 2 + x2);
    }
    return t;
  };
  // Bits (x1 x2): 00, 01, 10, 11.
  EXPECT_EQ(table(0, 0), 0b1000);  // x1 = 0 -> 0, else x2: AND
  EXPECT_EQ(table(2, 1), 0b1110);  // x1 = 1 -> 1, else x2: OR
  EXPECT_EQ(table(0, 2), 0b0100);  // x1 = 0 -> 0, else not x2: x1 AND NOT x2
  EXPECT_EQ(table(1, 0), 0b1000);  // x2 = 0 -> 0, else x1: AND again
  // Every code gives a canalysing function that depends on both inputs (no XOR, no constant).
  std::set<int> seen;
  for (int b3 = 0; b3 < 4; ++b3) {
    for (int b4 = 0; b4 < 4; ++b4) {
      const int t = table(b3, b4);
      EXPECT_NE(t, 0b0110);
      EXPECT_NE(t, 0b1001);
      EXPECT_NE(t, 0);
      EXPECT_NE(t, 0b1111);
      seen.insert(t);
    }
  }
  EXPECT_EQ(seen.size(), 8u);
}

TEST(Evolution, AHandMadeGenomeExpressesTheExpectedTf) {
  auto e = evo_params();
  e.decay = 0.0;
  // Gene: express TF index 2 (thesis TF3, beta up) when TF index 7 lies in [0, 0.2]
  // (canalysing on input 1 with value 0 -> output 0, else input 2 = TF0 in [0, 1]: AND).
  const auto genes = evo::parse(gene(7, 0, 0, 0, 0, 20, 0, 100, 2, 50), e);
  ASSERT_EQ(genes.size(), 1u);
  auto tf = evo::uniform(10);
  EXPECT_TRUE(evo::active(genes[0], tf));
  evo::express(tf, genes, e);
  expect_on_simplex(tf, "after expression");
  // 0.1 + 0.05, normalised by 1.05.
  EXPECT_NEAR(tf[2], 0.15 / 1.05, 1e-12);
  EXPECT_NEAR(tf[0], 0.1 / 1.05, 1e-12);
  for (int t = 0; t < 10; ++t) {
    if (t != 2) {
      EXPECT_LT(tf[static_cast<std::size_t>(t)], tf[2]);
    }
  }
  // TF7 above the interval: silent; only normalisation (a no-op) happens.
  std::vector<double> high(10, 0.05);
  high[7] = 0.55;
  EXPECT_FALSE(evo::active(genes[0], high));
  auto before = high;
  evo::express(high, genes, e);
  for (std::size_t t = 0; t < 10; ++t) EXPECT_NEAR(high[t], before[t], 1e-12);
  // Decay subtracts a constant and renormalises: small TFs die out.
  e.decay = 0.06;
  evo::express(high, {}, e);
  expect_on_simplex(high, "after decay");
  EXPECT_DOUBLE_EQ(high[0], 0.0);
  EXPECT_NEAR(high[7], 1.0, 1e-12);
  // Repeated expression drives TF3 up, and the phenotype then raises beta.
  e.decay = 0.01;
  tf = evo::uniform(10);
  evo::Phenotype ph;
  ph.beta = 2;
  for (int r = 0; r < 20; ++r) {
    evo::express(tf, genes, e);
    evo::apply_phenotype(ph, tf, e);
  }
  EXPECT_GT(tf[2] - tf[3], e.switch_threshold);
  EXPECT_GT(ph.beta, 2.0);
  EXPECT_LE(ph.beta, e.beta_max);
}

TEST(Evolution, PhenotypePairsSwitchSpeedBetaRed) {
  auto e = evo_params();
  evo::Phenotype ph;
  ph.speed_factor = 0.5;
  ph.beta = 3;
  std::vector<double> tf(10, 0.0);
  // TF1 - TF2 > lambda: faster; TF3 - TF4 < -lambda: lower beta; TF5 - TF6 > lambda: red.
  tf = {0.3, 0.1, 0.0, 0.2, 0.3, 0.1, 0, 0, 0, 0};
  evo::apply_phenotype(ph, tf, e);
  EXPECT_NEAR(ph.speed_factor, 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(ph.beta, 2.0);
  EXPECT_TRUE(ph.red);
  // Within +-lambda: no change.
  tf = {0.12, 0.1, 0.1, 0.12, 0.1, 0.12, 0.1, 0.1, 0.1, 0.04};
  evo::apply_phenotype(ph, tf, e);
  EXPECT_NEAR(ph.speed_factor, 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(ph.beta, 2.0);
  EXPECT_TRUE(ph.red);
  // The other way, with bounds.
  tf = {0.0, 0.3, 0.3, 0.0, 0.0, 0.3, 0.1, 0, 0, 0};
  for (int i = 0; i < 50; ++i) evo::apply_phenotype(ph, tf, e);
  EXPECT_DOUBLE_EQ(ph.speed_factor, e.speed_min);
  EXPECT_DOUBLE_EQ(ph.beta, e.beta_max);
  EXPECT_FALSE(ph.red);
}

TEST(Evolution, DiffusionGivesAFractionSharedAmongNeighbours) {
  auto e = evo_params();
  e.diffusion_threshold = 0.2;
  e.diffusion_fraction = 0.5;
  // Sender: TF0 = 0.6 (above), others small; it has 3 neighbours.
  std::vector<double> sender(10, 0.4 / 9);
  sender[0] = 0.6;
  evo::diffuse(sender, 3, {}, e);
  expect_on_simplex(sender, "sender");
  EXPECT_NEAR(sender[0], 0.3 / 0.7, 1e-12);  // kept half, then renormalised
  // Receiver hears a message carrying TF0 = 0.6 from a robot with 3 neighbours: + 0.5 x 0.6 / 3.
  std::vector<float> carried(10, static_cast<float>(0.4 / 9));
  carried[0] = 0.6f;
  std::vector<double> receiver = evo::uniform(10);
  evo::diffuse(receiver, 0, {evo::Heard{&carried, 3}}, e);
  expect_on_simplex(receiver, "receiver");
  EXPECT_NEAR(receiver[0], (0.1 + 0.5 * 0.6 / 3) / 1.1, 1e-7);
  // TFs at or below the threshold do not diffuse; a robot that heard nobody keeps its own.
  std::vector<double> low = evo::uniform(10);
  evo::diffuse(low, 0, {}, e);
  EXPECT_NEAR(low[0], 0.1, 1e-15);
}

TEST(Evolution, DiffusionMovesTfBetweenTwoRobotsThroughTheirBroadcasts) {
  // Robot 0 makes TF index 6 constitutively; robot 1 has a genome that makes
  // nothing. Their broadcasts go to each other: robot 1's TF6 rises above uniform.
  auto p = steady(Algorithm::kEvolution);
  p.evolution.diffusion_threshold = 0.15;
  p.evolution.diffusion_fraction = 0.3;
  auto p0 = p;
  p0.evolution.genome = gene(6, 6, 2, 1, 0, 100, 0, 100, 6, 100);  // TF6 in [0,1] -> 1: always on
  Controller a(0, p0, 1), b(1, p, 2);
  std::vector<Message> to_a, to_b;
  double b_first = -1;
  for (std::int64_t step = 0; step < 3000; ++step) {
    Observation oa, ob;
    oa.step = ob.step = step;
    oa.heard.swap(to_a);
    ob.heard.swap(to_b);
    to_a.clear();
    to_b.clear();
    const Decision da = a.step(oa);
    const Decision db = b.step(ob);
    if (da.broadcast) {
      ASSERT_EQ(da.broadcast->tfs.size(), 10u);
      to_b.push_back(*da.broadcast);
    }
    if (db.broadcast) {
      ASSERT_EQ(db.broadcast->tfs.size(), 10u);
      to_a.push_back(*db.broadcast);
      if (b_first < 0) b_first = b.tfs()[6];
    }
    expect_on_simplex(a.tfs(), "a");
    expect_on_simplex(b.tfs(), "b");
    if (HasFailure()) return;
  }
  EXPECT_GT(a.tfs()[6], 0.5) << "robot 0 makes TF6";
  EXPECT_GT(b.tfs()[6], 0.2) << "robot 1 received TF6 by diffusion (it makes none)";
  EXPECT_GT(b.tfs()[6], b_first);
  // Without the link, robot 1's TFs stay uniform.
  Controller alone(1, p, 2);
  for (std::int64_t step = 0; step < 3000; ++step) {
    Observation o;
    o.step = step;
    alone.step(o);
  }
  EXPECT_NEAR(alone.tfs()[6], 0.1, 1e-12);
}

TEST(Evolution, ThePhenotypeDrivesTheWheelsBetaAndRed) {
  auto p = steady(Algorithm::kEvolution);
  // Constitutive genes: TF index 1 (speed down), TF 2 (beta up), TF 4 (red on).
  for (int out : {1, 2, 4}) {
    const auto g = gene(9, 9, 2, 1, 0, 100, 0, 100, out, 100);
    p.evolution.genome.insert(p.evolution.genome.end(), g.begin(), g.end());
  }
  Driver d(p, 3);
  d.tick();
  EXPECT_DOUBLE_EQ(d.last.wheels.left, p.speed);
  EXPECT_DOUBLE_EQ(d.c.status().beta, 2.0);
  EXPECT_FALSE(d.c.status().red);
  for (int r = 0; r < 30; ++r) d.round();
  EXPECT_DOUBLE_EQ(d.c.phenotype().speed_factor, p.evolution.speed_min);
  d.tick();
  EXPECT_NEAR(d.last.wheels.left, p.speed * p.evolution.speed_min, 1e-15);
  EXPECT_DOUBLE_EQ(d.c.status().beta, p.evolution.beta_max);
  EXPECT_TRUE(d.c.status().red);
  EXPECT_EQ(d.round().broadcast->flags & kFlagRed, kFlagRed);
  expect_on_simplex(d.c.tfs(), "tfs");
  // Other algorithms carry no TFs.
  Driver b(steady(Algorithm::kBeta), 3);
  EXPECT_TRUE(b.round().broadcast->tfs.empty());
  EXPECT_TRUE(b.c.tfs().empty());
}

TEST(Evolution, TfsStayOnTheSimplexUnderRandomTraffic) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> base(0, 100);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    auto p = params(Algorithm::kEvolution);
    p.evolution.genome.resize(150);
    for (int& b : p.evolution.genome) b = base(rng);
    p.evolution.promoter_threshold = 15;
    p.evolution.decay = u(rng) * 0.05;
    p.evolution.diffusion_threshold = u(rng) * 0.2;
    p.evolution.diffusion_fraction = u(rng);
    Controller c(trial, p, static_cast<std::uint64_t>(trial));
    for (std::int64_t step = 0; step < 5000; ++step) {
      Observation o;
      o.step = step;
      if (u(rng) < 0.05) {
        Message m = msg(100 + static_cast<int>(u(rng) * 5), {});
        const int deg = static_cast<int>(u(rng) * 5);
        for (int k = 0; k < deg; ++k) m.neighbours.push_back(k);
        std::vector<double> t(10);
        for (double& v : t) v = u(rng);
        evo::normalise(t);
        m.tfs.assign(t.begin(), t.end());
        o.heard.push_back(m);
      }
      const Decision d = c.step(o);
      if (d.broadcast) {
        expect_on_simplex(c.tfs(), "controller");
        const auto& ph = c.phenotype();
        EXPECT_GE(ph.speed_factor, p.evolution.speed_min);
        EXPECT_LE(ph.speed_factor, p.evolution.speed_max);
        EXPECT_GE(ph.beta, p.evolution.beta_min);
        EXPECT_LE(ph.beta, p.evolution.beta_max);
        if (HasFailure()) return;
      }
    }
  }
}

// ---------------------------------------------------------------- the time contract, every algorithm

struct Ir {
  bool left = false, right = false, back = false;
};

struct Stats {
  int b_calls = 0;
  int steps = 0;
  int broadcasts = 0;
  int red_steps = 0;
  int labels = 0;
  std::set<State> states;
};

void expect_same_status(const Status& x, const Status& y, std::int64_t step) {
  ASSERT_EQ(x.state, y.state) << "step " << step;
  ASSERT_EQ(x.degree, y.degree) << "step " << step;
  ASSERT_EQ(x.red, y.red) << "step " << step;
  ASSERT_EQ(x.group, y.group) << "step " << step;
  ASSERT_EQ(x.insider, y.insider) << "step " << step;
  ASSERT_EQ(x.outsider, y.outsider) << "step " << step;
  ASSERT_EQ(x.beta, y.beta) << "step " << step;
}

/// Controller A is woken every step, B only at its hold's end or when a sensor
/// of its wake mask changed (light included), with the messages buffered since.
/// Their wheels, broadcasts and status (as the world would relay it: B's last)
/// must agree at every step.
void run_contract(Algorithm alg, std::uint64_t seed, Stats& stats) {
  ControllerParams p = params(alg);
  p.beta = 1 + static_cast<int>(seed % 3);
  p.group_betas = seed % 2 ? std::vector<int>{7, 3, 1} : std::vector<int>{5, 1};
  p.beta_matrix = scenario::Scenario::radial_matrix(
      seed % 2 ? scenario::RadialPreset::kTopologyA : scenario::RadialPreset::kTopologyB, {7, 3, 1});
  p.speed_ratio = seed % 2 ? 10.0 : -10.0;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (alg == Algorithm::kEvolution) {
    p.evolution.genome.resize(200);
    for (int& b : p.evolution.genome) b = static_cast<int>(u(rng) * 101) % 101;
    p.evolution.promoter_threshold = 20;
    p.evolution.switch_threshold = 0.02;
  }
  const int id = static_cast<int>(seed % 7);
  Controller a(id, p, 1000 + seed), b(id, p, 1000 + seed);
  constexpr int kSenders = 6;  // robots 10..15
  constexpr std::int64_t kStart = 123, kSteps = 8000;
  Ir base{};
  bool lit_base = false;
  std::vector<bool> present(kSenders, false), red(kSenders, false);
  std::vector<Message> buffered;
  bool b_started = false;
  Decision last_b;
  Ir b_ir{};
  bool b_lit = false;

  for (std::int64_t step = kStart; step < kStart + kSteps; ++step) {
    if (u(rng) < 0.012) base = u(rng) < 0.4 ? Ir{} : Ir{u(rng) < 0.5, u(rng) < 0.5, u(rng) < 0.4};
    Ir ir = base;
    if (u(rng) < 0.004) ir.left = !ir.left;
    if (u(rng) < 0.004) ir.right = !ir.right;
    // Light: long lit and dark spells plus one-step false readings (noise).
    if (u(rng) < 0.01) lit_base = !lit_base;
    bool lit = lit_base;
    if (u(rng) < 0.02) lit = !lit;

    std::vector<Message> arriving;
    for (int s = 0; s < kSenders; ++s) {
      const auto k = static_cast<std::size_t>(s);
      if (u(rng) < 0.003) present[k] = !present[k];
      if (u(rng) < 0.002) red[k] = !red[k];
      if (present[k] && u(rng) < 1.3 / 100) {
        Message m = msg(10 + s, {}, red[k] ? kFlagRed : 0u);
        for (int n = 0; n < 18; ++n) {
          if (n != 10 + s && u(rng) < 0.35) m.neighbours.push_back(n);
        }
        if (alg == Algorithm::kEvolution) {
          std::vector<double> t(10);
          for (double& v : t) v = u(rng) * u(rng);
          evo::normalise(t);
          m.tfs.assign(t.begin(), t.end());
        }
        arriving.push_back(m);
      }
    }

    Observation oa;
    oa.step = step;
    oa.ir_left = ir.left;
    oa.ir_right = ir.right;
    oa.ir_back = ir.back;
    oa.lit = lit;
    oa.heard = arriving;
    const Decision da = a.step(oa);
    ASSERT_GT(da.hold_until, step);
    ++stats.steps;
    stats.states.insert(a.status().state);
    stats.red_steps += a.status().red;
    stats.labels += a.status().insider || a.status().outsider;
    if (da.broadcast) ++stats.broadcasts;
    buffered.insert(buffered.end(), arriving.begin(), arriving.end());

    const std::uint8_t m = last_b.wake_mask;
    const bool changed = ((m & kWakeIrLeft) && ir.left != b_ir.left) || ((m & kWakeIrRight) && ir.right != b_ir.right) ||
                         ((m & kWakeIrBack) && ir.back != b_ir.back) || ((m & kWakeLight) && lit != b_lit);
    if (!b_started || step >= last_b.hold_until || changed) {
      b_started = true;
      Observation ob = oa;
      ob.heard = std::move(buffered);
      buffered.clear();
      last_b = b.step(ob);
      b_ir = ir;
      b_lit = lit;
      ++stats.b_calls;
      ASSERT_GT(last_b.hold_until, step);
      ASSERT_EQ(da.broadcast, last_b.broadcast) << "step " << step;
    } else {
      ASSERT_FALSE(da.broadcast.has_value()) << "A broadcasts at step " << step << " while B sleeps";
    }
    ASSERT_EQ(da.wheels, last_b.wheels) << "step " << step << " A state " << to_string(a.status().state);
    expect_same_status(a.status(), b.status(), step);
    if (alg == Algorithm::kEvolution) {
      ASSERT_EQ(a.tfs(), b.tfs()) << "step " << step;
    }
  }
}

TEST(AlgorithmsTimeContract, WakingOnlyAtAnnouncedEventsEqualsWakingEveryStep) {
  for (Algorithm alg : {Algorithm::kLocalisation, Algorithm::kTaxis, Algorithm::kConcentric, Algorithm::kRadial,
                        Algorithm::kAxis, Algorithm::kEvolution, Algorithm::kBeta, Algorithm::kAlpha,
                        Algorithm::kBasic}) {
    Stats stats;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      SCOPED_TRACE(testing::Message() << "alg " << scenario::to_string(alg) << " seed " << seed);
      run_contract(alg, seed, stats);
      if (HasFatalFailure()) return;
    }
    for (State s : {State::kForward, State::kBack, State::kRandom, State::kSpin, State::kReverse, State::kEscape,
                    State::kStop}) {
      EXPECT_TRUE(stats.states.count(s)) << to_string(s) << " never reached with " << scenario::to_string(alg);
    }
    EXPECT_LT(stats.b_calls, stats.steps / 3) << scenario::to_string(alg) << ": B should sleep most of the time";
    EXPECT_GT(stats.broadcasts, stats.steps / 160);
    if (alg == Algorithm::kTaxis || alg == Algorithm::kAxis) {
      EXPECT_GT(stats.red_steps, stats.steps / 5) << "light readings made robots red";
    }
    if (alg == Algorithm::kLocalisation) {
      EXPECT_GT(stats.labels, 0);
    }
  }
}

}  // namespace
}  // namespace swarm::agent
