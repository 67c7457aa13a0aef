# Final scores, seed statistics, bootstrap comparisons and gnuplot learning curves (torch-free).
add_library(seer_report report.cc)
target_link_libraries(seer_report PUBLIC seer_core)

seer_test(report_test SOURCES report_test.cc LIBS seer_report)
