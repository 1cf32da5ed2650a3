# ringtune::report: the only code that writes JSON reports (from typed summaries), the text
# tables, and atomic file output.
ringtune_add_library(report report_checks.cc report_compare.cc report_evaluate.cc report_sanity.cc report_tune.cc
  tables.cc)
target_link_libraries(ringtune_report PUBLIC ringtune_tune PRIVATE fmt::fmt)
