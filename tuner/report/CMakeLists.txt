# ringtune::report: the only code that writes JSON reports (from typed summaries), the text
# tables, and atomic file output.
ringtune_add_library(report report.cc)
target_link_libraries(ringtune_report PUBLIC ringtune_tune PRIVATE fmt::fmt)
