# swarm_report.py beside the executables, so that the launcher finds it in its own folder.
configure_file(swarm_report.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/swarm_report.py COPYONLY)
# The figures of a swarm sweep folder (swarm_report.py hands such a folder over to it).
configure_file(sweep_report.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/sweep_report.py COPYONLY)
configure_file(swarm_movie.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/swarm_movie.py COPYONLY)
# --version and one-line bad arguments, for both reports.
configure_file(report_cli.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/report_cli.py COPYONLY)
# One size, resolution and the same words for every figure (both reports and deploy/experiments/figures.py).
configure_file(figure_style.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/figure_style.py COPYONLY)
# The monitor's table of measures, read by both reports (measures.json comes from monitor's build).
configure_file(${PROJECT_SOURCE_DIR}/deploy/python/swarm_measures.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/swarm_measures.py COPYONLY)
