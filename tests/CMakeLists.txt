include(GoogleTest)
# Each area has its own folder of unit tests.
foreach(area monitor world agent scenario)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${area}/CMakeLists.txt)
    add_subdirectory(unit/${area})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()
# A swarm spread over several hosts: launcher units, swarm agents, the netns harness.
add_subdirectory(distributed)
add_subdirectory(bench)
