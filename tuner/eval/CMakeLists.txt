# ringtune::eval: scenarios, Plant assembly and the OpenMP loops (over scenarios, over gains).
ringtune_add_library(eval batch.cc plant.cc scenarios.cc trace.cc)
target_link_libraries(ringtune_eval PUBLIC ringtune_config OpenMP::OpenMP_CXX PRIVATE fmt::fmt)
