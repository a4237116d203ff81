# Placement of a run's agents (placement.hpp): its pure part, the Slurm node
# list and the hosts made of it (unit-tested in tests/unit/placement). The
# edge, remote.cpp and placement.cpp, is built into the swarm launcher (deploy/launcher).
add_library(swarm_placement_core STATIC slurm_nodes.cpp)
target_include_directories(swarm_placement_core PUBLIC ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm_placement_core PUBLIC swarm_launcher_core PRIVATE swarm_warnings)
