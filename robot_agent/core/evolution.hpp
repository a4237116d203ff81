// The evolution-beta-algorithm's genotype-phenotype mechanism (robot_agent/README.md "The algorithms",
// thesis ch. 6.3, fig. 6.40): pure functions on a robot's vector of
// transcription-factor (TF) concentrations, kept on the simplex (sum 1).
//
// One round, at its end (Controller::step):
//   broadcast the TFs; diffuse(); express(); apply_phenotype().
//
// Where the thesis names a mechanism but not its encoding or constants, the
// choice is ours [chosen] and every constant is a scenario key (evolution.*):
// - a gene starts at a base below promoter_threshold and needs its 10 bases
//   (an incomplete gene at the end of the genome is ignored); scanning goes on
//   after the gene's last base; at most max_genes genes are read;
// - TF ids: base mod tf_count (TF1..TF6 of the thesis are indices 0..5);
// - bases #3, #4 code a canalysing 2-input boolean function: #3 mod 2 picks
//   the canalysing input, (#3 / 2) mod 2 its canalysing value, #4 mod 2 the
//   output it forces, (#4 / 2) mod 2 whether otherwise the output is the other
//   input (0) or its negation (1): the eight canalysing functions of both inputs
//   (AND / OR with any negations);
// - a regulator is "in" when its concentration lies in [min, max] of its two
//   bases / 100 (bases #5, #6 and #7, #8);
// - all genes read the concentrations of the round's start (synchronous);
//   an active gene adds base#10 / 100 x expression_rate to TF base#9;
// - decay subtracts a constant (thesis: v := G(v) - epsilon), clamped at 0;
// - normalisation divides by the sum (all zero: uniform again);
// - diffusion: a TF above diffusion_threshold loses diffusion_fraction of
//   itself, shared evenly among the robot's neighbours; a receiver adds, per
//   message heard, fraction x TF / (the sender's neighbour-list length): both
//   numbers ride in the broadcast, so no extra exchange is needed. A robot
//   that heard nobody keeps its TFs;
// - phenotype: speed factor +- speed_step when TF1 - TF2 > / < +- switch_threshold,
//   beta likewise with TF3 - TF4, red on / off with TF5 - TF6; bounded.
#pragma once

#include <vector>

#include "common/genome.hpp"
#include "scenario/scenario.hpp"

namespace swarm::agent::evo {

/// The genes' reading is shared with swarm evolve (common/genome.hpp).
using Gene = swarm::genome::Gene;

/// Reads the genes of a genome (see the header comment).
std::vector<Gene> parse(const std::vector<int>& genome, const scenario::Evolution& e);

/// The canalysing boolean function of a gene on its two regulator states.
bool function(const Gene& g, bool in1, bool in2);

/// True when the gene expresses with these concentrations.
bool active(const Gene& g, const std::vector<double>& tf);

/// The uniform point of the simplex.
std::vector<double> uniform(int n);

/// Scales to sum 1 (negative values clamped to 0; all zero: uniform).
void normalise(std::vector<double>& tf);

/// Genotype operator, decay and normalisation: one round's expression.
void express(std::vector<double>& tf, const std::vector<Gene>& genes, const scenario::Evolution& e);

/// One message's share for the receiver: the sender's TFs and its neighbour-list length.
struct Heard {
  const std::vector<float>* tfs = nullptr;
  int sender_degree = 0;
};

/// Diffusion through this round's broadcasts: `own_degree` is the length of
/// the list the robot just broadcast, `heard` what it heard this round.
void diffuse(std::vector<double>& tf, int own_degree, const std::vector<Heard>& heard, const scenario::Evolution& e);

struct Phenotype {
  double speed_factor = 1.0;  ///< x the scenario's speed
  double beta = 2.0;
  bool red = false;
};

/// Phenotype operator: one step of each pair's switch.
void apply_phenotype(Phenotype& ph, const std::vector<double>& tf, const scenario::Evolution& e);

}  // namespace swarm::agent::evo
