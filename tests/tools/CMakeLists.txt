# Tests of the Python tools under tools/. They need only Debian's python3 with
# python3-numpy and python3-matplotlib; the tool under test is handed over by
# absolute path so the test does not depend on the build or working directory.
add_test(NAME tools_plot
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.py)
set_tests_properties(tools_plot PROPERTIES
  ENVIRONMENT "EXCAVATOR_PLOT_TOOL=${CMAKE_SOURCE_DIR}/tools/plot"
  LABELS "tools"
  TIMEOUT 600)
