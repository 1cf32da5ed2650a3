# The command line: CLI11, stdout/stderr, progress, signals and plot. The only code that sees
# CLI11. ringtune_cli holds the commands; the ringtune executable (main.cc) and ringtune-mpi
# (tuner/mpi/) both run them.
# `ringtune html` inlines two packages pinned in html/package-lock.json, which `npm ci` in
# html/ installs (.ci/deps.sh runs it); without them the build cannot write pages:
#  - plotly's basic partial bundle: the scatter traces of the scatter matrix and the card's
#    trace, without the WebGL traces, for fewer bytes for the browser to parse;
#  - d3's bundle, which draws the parallel coordinates (SVG axes, lines and brushes).
set(RINGTUNE_PLOTLY_PACKAGE plotly.js-basic-dist-min)
set(RINGTUNE_PLOTLY_DIR ${CMAKE_CURRENT_SOURCE_DIR}/html/node_modules/${RINGTUNE_PLOTLY_PACKAGE})
set(RINGTUNE_PLOTLY_JS ${RINGTUNE_PLOTLY_DIR}/plotly-basic.min.js)
set(RINGTUNE_D3_DIR ${CMAKE_CURRENT_SOURCE_DIR}/html/node_modules/d3)
set(RINGTUNE_D3_JS ${RINGTUNE_D3_DIR}/dist/d3.min.js)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/html/package-lock.json RINGTUNE_HTML_LOCK)
# Refuses to configure unless PACKAGE is installed in DIR, with FILE, at the lockfile's version.
function(ringtune_check_pinned package dir file)
  string(JSON pinned GET "${RINGTUNE_HTML_LOCK}" packages node_modules/${package} version)
  if(NOT EXISTS ${file} OR NOT EXISTS ${dir}/package.json)
    message(FATAL_ERROR "${package} ${pinned}, which `ringtune html` inlines, is not installed in "
      "${dir}: run `npm ci` in ${CMAKE_CURRENT_SOURCE_DIR}/html (bash .ci/deps.sh does it)")
  endif()
  file(READ ${dir}/package.json package_json)
  string(JSON installed GET "${package_json}" version)
  if(NOT installed STREQUAL pinned)
    message(FATAL_ERROR "${package} ${installed} is installed in ${dir}, but "
      "html/package-lock.json pins ${pinned}: run `npm ci` in ${CMAKE_CURRENT_SOURCE_DIR}/html")
  endif()
  set(${package}_PINNED ${pinned} PARENT_SCOPE)
endfunction()
ringtune_check_pinned(${RINGTUNE_PLOTLY_PACKAGE} ${RINGTUNE_PLOTLY_DIR} ${RINGTUNE_PLOTLY_JS})
ringtune_check_pinned(d3 ${RINGTUNE_D3_DIR} ${RINGTUNE_D3_JS})
set(RINGTUNE_HTML_ASSETS ${CMAKE_CURRENT_BINARY_DIR}/html_assets.cc)
set(RINGTUNE_HTML_INPUTS ${RINGTUNE_PLOTLY_JS} ${RINGTUNE_PLOTLY_DIR}/package.json
  ${RINGTUNE_D3_JS} ${RINGTUNE_D3_DIR}/package.json ${RINGTUNE_D3_DIR}/LICENSE
  ${CMAKE_CURRENT_SOURCE_DIR}/html/page.html ${CMAKE_CURRENT_SOURCE_DIR}/html/page.css
  ${CMAKE_CURRENT_SOURCE_DIR}/html/page.js)
add_custom_command(OUTPUT ${RINGTUNE_HTML_ASSETS}
  COMMAND ${CMAKE_COMMAND} -DHTML_DIR=${CMAKE_CURRENT_SOURCE_DIR}/html
          -DPLOTLY_DIR=${RINGTUNE_PLOTLY_DIR} -DPLOTLY_JS=${RINGTUNE_PLOTLY_JS}
          -DD3_DIR=${RINGTUNE_D3_DIR} -DD3_JS=${RINGTUNE_D3_JS} -DOUTPUT=${RINGTUNE_HTML_ASSETS}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/html/embed_html.cmake
  DEPENDS ${RINGTUNE_HTML_INPUTS} ${CMAKE_CURRENT_SOURCE_DIR}/html/embed_html.cmake
  COMMENT "Embedding plotly.js ${${RINGTUNE_PLOTLY_PACKAGE}_PINNED}, d3 ${d3_PINNED} and the html page")
# The generated literals are long (the bundle is one line): built without the warning flags.
add_library(ringtune_html_assets OBJECT ${RINGTUNE_HTML_ASSETS})
target_include_directories(ringtune_html_assets PRIVATE ${PROJECT_SOURCE_DIR})

add_library(ringtune_cli STATIC cli.cc cmd_compare.cc cmd_evaluate.cc cmd_html.cc cmd_plot.cc
  cmd_sanity.cc cmd_simulate.cc cmd_tune.cc cmd_pick.cc cmd_config.cc cmd_sensitivity.cc pick.cc
  simd_option.cc
  $<TARGET_OBJECTS:ringtune_html_assets>)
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
