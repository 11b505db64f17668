# Tests of the Python tools under tools/. They need only Debian's python3 with
# python3-numpy and python3-matplotlib; the tool under test is handed over by
# absolute path so the test does not depend on the build or working directory.
add_test(NAME tools_plot
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.py)
set_tests_properties(tools_plot PROPERTIES
  ENVIRONMENT "EXCAVATOR_PLOT_TOOL=${CMAKE_SOURCE_DIR}/tools/plot"
  LABELS "tools"
  TIMEOUT 600)

# The command-line programs as a user runs them: options, exit codes, configuration diagnostics,
# the files --out writes and the printed table (each program by its built path).
add_test(NAME tools_excavator_sim_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_excavator_sim_cli.py)
set_tests_properties(tools_excavator_sim_cli PROPERTIES
  ENVIRONMENT "EXCAVATOR_SIM=$<TARGET_FILE:excavator-sim>"
  LABELS "tools"
  TIMEOUT 600)

add_test(NAME tools_excavator_gains_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_excavator_gains_cli.py)
set_tests_properties(tools_excavator_gains_cli PROPERTIES
  ENVIRONMENT "EXCAVATOR_GAINS=$<TARGET_FILE:excavator-gains>"
  LABELS "tools"
  TIMEOUT 120)
