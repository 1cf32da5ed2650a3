# ringtune::objectives: streaming metrics and their aggregation over scenarios. Needs core.
# batch_group_*.cc are the batched (SIMD lane) metrics at each width: the x86-64 ones are
# compiled for their target only (-mavx2; -mavx512f -mavx512dq; never -mfma) and called only
# where the CPU has it, so the library runs on any x86-64; elsewhere only the scalar width.
set(RINGTUNE_LANE_SOURCES batch_group_scalar.cc)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  list(APPEND RINGTUNE_LANE_SOURCES batch_group_avx2.cc batch_group_avx512.cc)
  set_source_files_properties(batch_group_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(batch_group_avx512.cc PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-mavx512dq")
  set(RINGTUNE_X86_LANES ON)
endif()
ringtune_add_library(objectives aggregate.cc batch_metrics.cc metrics.cc residuals.cc
  ${RINGTUNE_LANE_SOURCES})
target_link_libraries(ringtune_objectives PUBLIC ringtune_core)
if(RINGTUNE_X86_LANES)
  target_compile_definitions(ringtune_objectives PRIVATE RINGTUNE_X86_LANES=1)
endif()
