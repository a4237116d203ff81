// How a genome of the evolution-beta-algorithm is read into genes (robot_agent/README.md "The algorithms",
// thesis ch. 6.3): shared by the agent, which expresses the genes
// (robot_agent/core/evolution.hpp), and `swarm evolve`, which counts them
// (deploy/evolve). Header-only; plain numbers in, so that neither needs the other.
//
// A gene starts at a base below promoter_threshold and needs its 10 bases (an
// incomplete gene at the end of the genome is ignored); scanning goes on after
// the gene's last base; at most max_genes genes are read. TF ids: base mod
// tf_count. Bases #3, #4 code a canalysing 2-input boolean function, #5..#8 the
// regulators' activity intervals (/ 100), #9 the TF expressed and #10 / 100 x
// expression_rate the amount it adds.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace swarm::genome {

struct Gene {
  int reg1 = 0;            ///< TF index of the first regulator
  int reg2 = 0;
  int canalysing = 0;      ///< which input canalyses: 0 reg1, 1 reg2
  bool canal_value = false;
  bool canal_output = false;
  bool negate_other = false;
  double lo1 = 0.0, hi1 = 0.0;  ///< activity interval of reg1 (concentration)
  double lo2 = 0.0, hi2 = 0.0;
  int out = 0;             ///< TF index expressed
  double amount = 0.0;     ///< concentration added when active
};

/// The scenario's evolution.* keys that decide how a genome reads.
struct ReadingRules {
  int tf_count = 10;
  int promoter_threshold = 10;
  int max_genes = 100;
  double expression_rate = 0.1;
};

/// Reads the genes of a genome (see the header comment).
inline std::vector<Gene> parse(const std::vector<int>& genome, const ReadingRules& r) {
  std::vector<Gene> genes;
  const int n = r.tf_count;
  std::size_t i = 0;
  while (i + 10 < genome.size() && static_cast<int>(genes.size()) < r.max_genes) {
    if (genome[i] >= r.promoter_threshold) {
      ++i;
      continue;
    }
    const int* b = genome.data() + i;  // b[1..10]: the bases
    Gene g;
    g.reg1 = b[1] % n;
    g.reg2 = b[2] % n;
    g.canalysing = b[3] % 2;
    g.canal_value = (b[3] / 2) % 2 != 0;
    g.canal_output = b[4] % 2 != 0;
    g.negate_other = (b[4] / 2) % 2 != 0;
    g.lo1 = std::min(b[5], b[6]) / 100.0;
    g.hi1 = std::max(b[5], b[6]) / 100.0;
    g.lo2 = std::min(b[7], b[8]) / 100.0;
    g.hi2 = std::max(b[7], b[8]) / 100.0;
    g.out = b[9] % n;
    g.amount = b[10] / 100.0 * r.expression_rate;
    genes.push_back(g);
    i += 11;
  }
  return genes;
}

}  // namespace swarm::genome
