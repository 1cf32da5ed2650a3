# ringtune::objectives: streaming metrics and their aggregation over scenarios. Needs core.
ringtune_add_library(objectives aggregate.cc metrics.cc residuals.cc)
target_link_libraries(ringtune_objectives PUBLIC ringtune_core)
