# ringtune::tune: the tuning problem, archive, journal, the driver interface with the NLopt and
# Ceres drivers, and tune / compare / sanity, each returning a typed summary.
ringtune_add_library(tune ceres_driver.cc compare.cc design_driver.cc hypervolume.cc journal.cc
  knee.cc nlopt_driver.cc pareto_archive.cc problem.cc refine_driver.cc sanity.cc search_options.cc
  sensitivity.cc space.cc surrogate.cc tune.cc verify.cc)
target_link_libraries(ringtune_tune PUBLIC ringtune_eval PRIVATE NLopt::nlopt Ceres::ceres fmt::fmt
  OpenMP::OpenMP_CXX)
