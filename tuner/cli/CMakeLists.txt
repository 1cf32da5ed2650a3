# The command line: CLI11, stdout/stderr, progress, signals and plot. The only code that sees
# CLI11. ringtune_cli holds the commands; the ringtune executable (main.cc) and ringtune-mpi
# (tuner/mpi/) both run them.
add_library(ringtune_cli STATIC cli.cc cmd_compare.cc cmd_evaluate.cc cmd_plot.cc cmd_sanity.cc
  cmd_simulate.cc cmd_tune.cc cmd_pick.cc cmd_config.cc pick.cc simd_option.cc)
target_include_directories(ringtune_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ringtune_cli PUBLIC ringtune_report CLI11::CLI11 fmt::fmt)
target_compile_options(ringtune_cli PRIVATE ${RINGTUNE_WARNINGS})
# The source tree's copy of the plot script, the last place the binary looks for it.
target_compile_definitions(ringtune_cli PRIVATE
  RINGTUNE_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot/ringtune_plot.py")

add_executable(ringtune main.cc)
target_link_libraries(ringtune PRIVATE ringtune_cli)
target_compile_options(ringtune PRIVATE ${RINGTUNE_WARNINGS})
install(TARGETS ringtune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS plot/ringtune_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/ringtune)
# The plot script's report reader and the schemas it validates its inputs against.
install(FILES plot/ringtune_reports.py DESTINATION ${CMAKE_INSTALL_DATADIR}/ringtune)
file(GLOB RINGTUNE_PLOT_SCHEMAS ${PROJECT_SOURCE_DIR}/schemas/*.schema.json)
install(FILES ${RINGTUNE_PLOT_SCHEMAS} DESTINATION ${CMAKE_INSTALL_DATADIR}/ringtune/schemas)
