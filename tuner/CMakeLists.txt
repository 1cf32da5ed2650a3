# The tuner's modules, one library each and one direction: config <- eval <- tune <- report,
# the ringtune executable over them (cli/) and, with RINGTUNE_MPI, ringtune-mpi (mpi/).
add_subdirectory(config)
add_subdirectory(eval)
add_subdirectory(tune)
add_subdirectory(report)
add_subdirectory(cli)
if(RINGTUNE_MPI)
  add_subdirectory(mpi)
endif()
