# The ringtune executable: CLI11, stdout/stderr, progress, signals and plot. The only code that
# sees CLI11.
add_executable(ringtune main.cc cli.cc cmd_compare.cc cmd_evaluate.cc cmd_plot.cc cmd_sanity.cc
  cmd_simulate.cc cmd_tune.cc cmd_pick.cc cmd_config.cc pick.cc simd_option.cc)
target_include_directories(ringtune PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ringtune PRIVATE ringtune_report CLI11::CLI11 fmt::fmt)
target_compile_options(ringtune PRIVATE ${RINGTUNE_WARNINGS})
# The source tree's copy of the plot script, the last place the binary looks for it.
target_compile_definitions(ringtune PRIVATE
  RINGTUNE_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot/ringtune_plot.py")
install(TARGETS ringtune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS plot/ringtune_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/ringtune)
