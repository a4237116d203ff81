# swarm_report.py beside the executables, so that the launcher finds it in its own folder.
configure_file(swarm_report.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/swarm_report.py COPYONLY)
configure_file(swarm_movie.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/swarm_movie.py COPYONLY)
