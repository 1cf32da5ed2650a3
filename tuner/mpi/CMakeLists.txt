# ringtune-mpi: the CLI's evaluate, tune, compare and sanity over MPI ranks (OpenMPI), with the
# MpiDistributor. Built with -DRINGTUNE_MPI=ON (the default when MPI is found).
add_executable(ringtune-mpi main.cc mpi_distributor.cc)
target_link_libraries(ringtune-mpi PRIVATE ringtune_cli MPI::MPI_CXX)
target_compile_options(ringtune-mpi PRIVATE ${RINGTUNE_WARNINGS})
install(TARGETS ringtune-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
