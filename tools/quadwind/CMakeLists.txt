# the quadwind program: main.c dispatches to one file per command, each thin
# over the libraries (docs/architecture.md, "Adding a command").
add_executable(quadwind
  main.c args.c cmd_run.c cmd_paper.c cmd_check.c cmd_plot.c cmd_params.c cmd_wind.c
  cmd_sweep.c cmd_sitl.c)
target_link_libraries(quadwind PRIVATE quadwind_campaign quadwind_plot quadwind_sitl quadwind_io)
# build/quadwind, where the README and the scripts run it
set_target_properties(quadwind PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS quadwind RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
