# core: the closed-loop model and simulator. Depends on Eigen only.
add_library(ringtune_core leader.cc simulate.cc)
target_include_directories(ringtune_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ringtune_core PUBLIC Eigen3::Eigen)
target_compile_options(ringtune_core PRIVATE ${RINGTUNE_WARNINGS})
