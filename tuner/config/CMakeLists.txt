# ringtune::config: the config schema, its visitors and IsValid() boundaries, loading, --set
# overrides and the embedded configs (configs/*.json as "builtin:NAME").
file(GLOB RINGTUNE_CONFIG_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/*.json)
set(RINGTUNE_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/embedded_configs.cc)
add_custom_command(OUTPUT ${RINGTUNE_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DCONFIG_DIR=${PROJECT_SOURCE_DIR}/configs -DOUTPUT=${RINGTUNE_EMBEDDED}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_configs.cmake
  DEPENDS ${RINGTUNE_CONFIG_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_configs.cmake
  COMMENT "Embedding configs/*.json")

ringtune_add_library(config builtin.cc config_io.cc gains.cc io.cc json_text.cc load.cc overrides.cc
  schema.cc
  nlopt_names.cc validate.cc version.cc ${RINGTUNE_EMBEDDED})
target_link_libraries(ringtune_config PUBLIC ringtune_objectives nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
set_source_files_properties(version.cc PROPERTIES COMPILE_DEFINITIONS
  "RINGTUNE_VERSION=\"${PROJECT_VERSION}\";RINGTUNE_GIT_HASH=\"${RINGTUNE_GIT_HASH}\"")
