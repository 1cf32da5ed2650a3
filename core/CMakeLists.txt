# ringtune::core: the closed-loop model and simulator. Depends on Eigen only.
ringtune_add_library(core lane_setup.cc leader.cc simulate.cc)
target_link_libraries(ringtune_core PUBLIC Eigen3::Eigen)
