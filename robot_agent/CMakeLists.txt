add_library(swarm_agent_core STATIC core/controller.cpp core/traits.cpp core/evolution.cpp core/answer.cpp)
target_include_directories(swarm_agent_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_agent_core PUBLIC swarm_scenario swarm_common PRIVATE swarm_warnings)
# The agent's DDS edge and main, shared by robot_agent and every SDK program.
add_library(swarm_agent_edge STATIC dds/agent_node.cpp dds/agent_main.cpp dds/security_warmup.cpp)
find_package(OpenSSL REQUIRED)
target_link_libraries(swarm_agent_edge PUBLIC swarm_agent_core swarm_scenario PRIVATE swarm_dds swarm_common swarm_process CLI11::CLI11 spdlog::spdlog OpenSSL::Crypto ${CMAKE_DL_LIBS} swarm_warnings)
add_executable(robot_agent main.cpp)
target_link_libraries(robot_agent PRIVATE swarm_agent_edge swarm_warnings)
# The SDK: your own controller as one class (robot_agent/README.md).
add_library(swarm_sdk STATIC sdk/sdk.cpp)
target_link_libraries(swarm_sdk PUBLIC swarm_agent_edge PRIVATE swarm_warnings)
add_library(swarm::sdk ALIAS swarm_sdk)  # the installed package's name for it (sdk/package)
add_subdirectory(sdk/package)
# The example robot program (lands in <build>/bin beside robot_agent).
add_executable(neighbour_keeper examples/neighbour_keeper.cpp)
target_link_libraries(neighbour_keeper PRIVATE swarm::sdk swarm_warnings)
