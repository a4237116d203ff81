// neighbour_keeper: the example controller (neighbour_keeper.hpp) as a robot
// program. Run it as every robot of a run:
//   swarm run --set 'agent_command=[neighbour_keeper, --k, 4]'
#include "neighbour_keeper.hpp"  // beside this file, in the tree and in a copy of this folder

int main(int argc, char** argv) { return swarm::sdk::run<swarm::examples::NeighbourKeeper>(argc, argv); }
