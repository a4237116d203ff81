// neighbour_keeper: the example controller (neighbour_keeper.hpp) as a robot
// program. Run it as every robot of a run:
//   swarm run --set 'agent_command=[neighbour_keeper, --k, 4]'
#include "robot_agent/examples/neighbour_keeper.hpp"

int main(int argc, char** argv) { return swarm::sdk::run<swarm::examples::NeighbourKeeper>(argc, argv); }
