# swarm export (Node.js): a stub beside the executables that runs the script
# here, so that its node_modules (npm ci by deploy/install_deps.sh) resolve.
configure_file(swarm_export_stub.js.in ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/swarm_export.js @ONLY)
