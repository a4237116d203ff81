#include "robot_agent/core/evolution.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::agent::evo {

std::vector<Gene> parse(const std::vector<int>& genome, const scenario::Evolution& e) {
  return swarm::genome::parse(genome, {e.tf_count, e.promoter_threshold, e.max_genes, e.expression_rate});
}

bool function(const Gene& g, bool in1, bool in2) {
  const bool c = g.canalysing == 0 ? in1 : in2;
  const bool other = g.canalysing == 0 ? in2 : in1;
  if (c == g.canal_value) return g.canal_output;
  return g.negate_other ? !other : other;
}

bool active(const Gene& g, const std::vector<double>& tf) {
  const double v1 = tf[static_cast<std::size_t>(g.reg1)];
  const double v2 = tf[static_cast<std::size_t>(g.reg2)];
  return function(g, v1 >= g.lo1 && v1 <= g.hi1, v2 >= g.lo2 && v2 <= g.hi2);
}

std::vector<double> uniform(int n) { return std::vector<double>(static_cast<std::size_t>(n), 1.0 / n); }

void normalise(std::vector<double>& tf) {
  double sum = 0.0;
  for (double& v : tf) {
    if (!(v > 0.0)) v = 0.0;  // also clears NaN
    sum += v;
  }
  if (sum <= 0.0) {
    tf = uniform(static_cast<int>(tf.size()));
    return;
  }
  for (double& v : tf) v /= sum;
}

void express(std::vector<double>& tf, const std::vector<Gene>& genes, const scenario::Evolution& e) {
  std::vector<double> added(tf.size(), 0.0);
  for (const Gene& g : genes) {
    if (active(g, tf)) added[static_cast<std::size_t>(g.out)] += g.amount;
  }
  for (std::size_t t = 0; t < tf.size(); ++t) tf[t] = std::max(0.0, tf[t] + added[t] - e.decay);
  normalise(tf);
}

void diffuse(std::vector<double>& tf, int own_degree, const std::vector<Heard>& heard, const scenario::Evolution& e) {
  const double theta = e.diffusion_threshold;
  const double gamma = e.diffusion_fraction;
  std::vector<double> next = tf;
  if (own_degree > 0) {
    for (std::size_t t = 0; t < tf.size(); ++t) {
      if (tf[t] > theta) next[t] -= gamma * tf[t];
    }
  }
  for (const Heard& h : heard) {
    if (!h.tfs || h.sender_degree <= 0) continue;
    const std::size_t m = std::min(tf.size(), h.tfs->size());
    for (std::size_t t = 0; t < m; ++t) {
      const double v = (*h.tfs)[t];
      if (std::isfinite(v) && v > theta) next[t] += gamma * v / h.sender_degree;
    }
  }
  tf.swap(next);
  normalise(tf);
}

void apply_phenotype(Phenotype& ph, const std::vector<double>& tf, const scenario::Evolution& e) {
  const double lambda = e.switch_threshold;
  auto pair = [&](std::size_t up) { return tf[up] - tf[up + 1]; };
  const double ds = pair(0), db = pair(2), dr = pair(4);
  if (ds > lambda) ph.speed_factor += e.speed_step;
  else if (ds < -lambda) ph.speed_factor -= e.speed_step;
  ph.speed_factor = std::clamp(ph.speed_factor, e.speed_min, e.speed_max);
  if (db > lambda) ph.beta += e.beta_step;
  else if (db < -lambda) ph.beta -= e.beta_step;
  ph.beta = std::clamp(ph.beta, e.beta_min, e.beta_max);
  if (dr > lambda) ph.red = true;
  else if (dr < -lambda) ph.red = false;
}

}  // namespace swarm::agent::evo
