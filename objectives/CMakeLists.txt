# objectives: streaming metrics and their aggregation over scenarios. Depends on core.
file(GLOB RINGTUNE_OBJECTIVES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(ringtune_objectives ${RINGTUNE_OBJECTIVES_SOURCES})
target_link_libraries(ringtune_objectives PUBLIC ringtune_core)
target_compile_options(ringtune_objectives PRIVATE ${RINGTUNE_WARNINGS})
