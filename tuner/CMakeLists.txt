# tuner: configs, scenario batches (the one OpenMP loop), optimiser drivers, Pareto archive,
# reports and the command-line tool. Depends on objectives and core.
file(GLOB RINGTUNE_TUNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM RINGTUNE_TUNER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)

# configs/*.json are embedded in the binary ("builtin:NAME").
file(GLOB RINGTUNE_CONFIG_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/*.json)
set(RINGTUNE_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/embedded_configs.cc)
add_custom_command(OUTPUT ${RINGTUNE_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DCONFIG_DIR=${PROJECT_SOURCE_DIR}/configs -DOUTPUT=${RINGTUNE_EMBEDDED}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_configs.cmake
  DEPENDS ${RINGTUNE_CONFIG_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_configs.cmake
  COMMENT "Embedding configs/*.json")

add_library(ringtune_tuner ${RINGTUNE_TUNER_SOURCES} ${RINGTUNE_EMBEDDED})
target_link_libraries(ringtune_tuner PUBLIC ringtune_objectives nlohmann_json::nlohmann_json
  NLopt::nlopt Ceres::ceres OpenMP::OpenMP_CXX fmt::fmt CLI11::CLI11)
target_compile_definitions(ringtune_tuner PUBLIC
  RINGTUNE_VERSION="${PROJECT_VERSION}" RINGTUNE_GIT_HASH="${RINGTUNE_GIT_HASH}")
target_compile_options(ringtune_tuner PRIVATE ${RINGTUNE_WARNINGS})
target_compile_definitions(ringtune_tuner PRIVATE RINGTUNE_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot/ringtune_plot.py")

add_executable(ringtune main.cc)
target_link_libraries(ringtune PRIVATE ringtune_tuner)
target_compile_options(ringtune PRIVATE ${RINGTUNE_WARNINGS})
