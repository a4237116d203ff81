add_library(swarm_world_core STATIC medium.cpp physics.cpp world.cpp faults.cpp lockstep.cpp stepper.cpp live_faults.cpp)
target_include_directories(swarm_world_core PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm_world_core PUBLIC Eigen3::Eigen swarm_scenario swarm_common PRIVATE box2d::box2d yaml-cpp swarm_warnings)
