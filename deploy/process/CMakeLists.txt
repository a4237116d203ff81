# Child processes for every tool that starts them: spawn, reap, a pool, the
# stop signals (process.hpp); a run's set of children (children.hpp). Used by
# the launcher, swarm sweep, swarm evolve and the placements.
add_library(swarm_process STATIC process.cpp children.cpp fork_server.cpp)
target_include_directories(swarm_process PUBLIC ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm_process PRIVATE swarm_warnings)
