// What distinguishes the nine algorithms (robot_agent/README.md "The algorithms"), as one table: every
// place of the controller that depends on the algorithm asks its traits
// instead of switching over the algorithm.
#pragma once

#include "scenario/scenario.hpp"

namespace swarm::agent {

struct AlgorithmTraits {
  /// The rule applied at the end of a round.
  enum class Rule { kBasic, kAlpha, kBeta };
  /// Where the beta threshold of a lost robot comes from.
  enum class Beta {
    kNone,       ///< basic, alpha: no beta
    kFixed,      ///< the scenario's beta
    kGroup,      ///< concentric: group_betas[own group]
    kMatrix,     ///< radial: beta_matrix[own group][lost robot's group]
    kPhenotype,  ///< evolution: the robot's current beta
  };
  /// How the robot's group is formed (Status::group).
  enum class Group { kNone, kConcentric, kIdMod3 };
  /// Where red comes from; a red-aware rule (losing a red neighbour: BACK) iff not kNever.
  enum class Red { kNever, kLight, kPhenotype };
  /// Forward speed.
  enum class Speed { kNominal, kAxis, kPhenotype };

  scenario::Algorithm algorithm;
  Rule rule;
  Beta beta;
  Group group;
  Red red;
  Speed speed;
  bool localises;  ///< insider / outsider labels each round
  bool evolves;    ///< genome, TFs in the broadcast, phenotype each round
};

/// The traits of an algorithm (a table indexed by the enum).
const AlgorithmTraits& traits(scenario::Algorithm a);

}  // namespace swarm::agent
