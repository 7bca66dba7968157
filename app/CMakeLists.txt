# The aftmesh command-line tool: one executable, one subcommand per job.
add_executable(aftmesh main.cpp canvas.cpp commands.cpp mesh3d.cpp histogram.cpp plot.cpp progress.cpp)
target_sources(aftmesh PRIVATE json_output.cpp inspect.cpp inspect_picture.cpp)
target_sources(aftmesh PRIVATE convert.cpp metric_cmd.cpp metric_options.cpp remesh_cmd.cpp remesh_report.cpp)
target_sources(aftmesh PRIVATE adapt_cmd.cpp adapt_summary.cpp external_command.cpp line_plot.cpp)
target_link_libraries(aftmesh PRIVATE aftmesh::remesh aftmesh::solver_io CLI11::CLI11 PkgConfig::CAIRO)
aftmesh_set_warnings(aftmesh)
install(TARGETS aftmesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
