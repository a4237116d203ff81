# The example robot program, built out of the tree against the installed SDK:
#   cmake --install BUILD --prefix PREFIX --component sdk
#   cmake -S robot_agent/examples -B build-example -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-example
# (In the tree, robot_agent/CMakeLists.txt builds the same program into <build>/bin.)
cmake_minimum_required(VERSION 3.22)
project(swarm_examples LANGUAGES C CXX)

find_package(swarm 0.1 REQUIRED)
add_executable(neighbour_keeper neighbour_keeper.cpp)
target_link_libraries(neighbour_keeper PRIVATE swarm::sdk)
