# Tests of the Python tools under tools/. They need only Debian's python3 with
# python3-numpy and python3-matplotlib; the tool under test is handed over by
# absolute path so the test does not depend on the build or working directory.
add_test(NAME tools_plot
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.py)
set_tests_properties(tools_plot PROPERTIES
  ENVIRONMENT "EXCAVATOR_PLOT_TOOL=${CMAKE_SOURCE_DIR}/tools/plot"
  LABELS "tools"
  TIMEOUT 600)

# tools/robustness-study over the whole grid, on this build's excavator-sim (one run at a time).
add_test(NAME tools_robustness_study
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_robustness_study.py)
set_tests_properties(tools_robustness_study PROPERTIES
  ENVIRONMENT "ROBUSTNESS_STUDY=${CMAKE_SOURCE_DIR}/tools/robustness-study;EXCAVATOR_BIN=$<TARGET_FILE_DIR:excavator-sim>"
  LABELS "tools"
  TIMEOUT 600)

# The command-line programs as a user runs them: options, exit codes, configuration diagnostics,
# the files --out writes and the printed table (each program by its built path).
add_test(NAME tools_excavator_sim_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_excavator_sim_cli.py)
set_tests_properties(tools_excavator_sim_cli PROPERTIES
  ENVIRONMENT "EXCAVATOR_SIM=$<TARGET_FILE:excavator-sim>;EXCAVATOR_PLANT=$<TARGET_FILE:excavator-plant>"
  LABELS "tools"
  TIMEOUT 600)

add_test(NAME tools_excavator_gains_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_excavator_gains_cli.py)
set_tests_properties(tools_excavator_gains_cli PROPERTIES
  ENVIRONMENT "EXCAVATOR_GAINS=$<TARGET_FILE:excavator-gains>"
  LABELS "tools"
  TIMEOUT 120)

# excavator-hil-report on damaged run folders: malformed logs (file, line, column; exit 4) and
# a --mode or --scenario the run did not have (exit 2), against a well-formed folder.
add_test(NAME tools_excavator_hil_report_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_excavator_hil_report_cli.py)
set_tests_properties(tools_excavator_hil_report_cli PROPERTIES
  ENVIRONMENT "EXCAVATOR_HIL_REPORT=$<TARGET_FILE:excavator-hil-report>"
  LABELS "tools"
  TIMEOUT 120)

# tools/bench's options and errors (each checked before anything is built), and its table from
# fake benchmark programs with known times: medians, ratios, "n/a" for what a baseline lacks.
add_test(NAME tools_bench_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_cli.py)
set_tests_properties(tools_bench_cli PROPERTIES
  ENVIRONMENT "EXCAVATOR_BENCH_TOOL=${CMAKE_SOURCE_DIR}/tools/bench"
  LABELS "tools"
  TIMEOUT 120)

# tools/trace plot (tools/excavator_trace/plot_signals.py) on the golden traces: the PNG's size,
# E2E-rejected frames marked and not plotted (counted against stats --json), --signal, bad input.
add_test(NAME tools_trace_plot
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_trace_plot.py)
set_tests_properties(tools_trace_plot PROPERTIES
  ENVIRONMENT "EXCAVATOR_TRACE=$<TARGET_FILE:excavator-trace>"
  LABELS "tools"
  TIMEOUT 120)

# The sensor-set latency of excavator-hil-report on hand-built logs (tools/hil/sensor_set_latency).
excavator_add_gtest(test_sensor_set_latency
  SOURCES sensor_set_latency_test.cpp
  LIBS excavator_sensor_set_latency
  LABELS unit)
