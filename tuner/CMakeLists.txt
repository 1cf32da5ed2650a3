# tuner: configs, scenario batches (the one OpenMP loop), optimiser drivers, Pareto archive,
# reports and the command-line tool. Depends on objectives and core.
file(GLOB RINGTUNE_TUNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM RINGTUNE_TUNER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(ringtune_tuner ${RINGTUNE_TUNER_SOURCES})
target_link_libraries(ringtune_tuner PUBLIC ringtune_objectives nlohmann_json::nlohmann_json
  NLopt::nlopt Ceres::ceres OpenMP::OpenMP_CXX fmt::fmt)
target_compile_definitions(ringtune_tuner PUBLIC
  RINGTUNE_VERSION="${PROJECT_VERSION}" RINGTUNE_GIT_HASH="${RINGTUNE_GIT_HASH}")
target_compile_options(ringtune_tuner PRIVATE ${RINGTUNE_WARNINGS})

add_executable(ringtune main.cc)
target_link_libraries(ringtune PRIVATE ringtune_tuner CLI11::CLI11)
target_compile_options(ringtune PRIVATE ${RINGTUNE_WARNINGS})
