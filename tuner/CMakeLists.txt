# The tuner's modules, one library each and one direction: config <- eval <- tune <- report,
# and the ringtune executable over them (cli/).
add_subdirectory(config)
add_subdirectory(eval)
add_subdirectory(tune)
add_subdirectory(report)
add_subdirectory(cli)
