add_library(swarm_monitor_core STATIC geometry.cpp metrics.cpp recorder.cpp)
target_include_directories(swarm_monitor_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_monitor_core PUBLIC Eigen3::Eigen swarm_scenario PRIVATE Boost::graph swarm_warnings)
