# Unit tests of firmware/control against the default configuration: the paper's gain numbers,
# the closed-loop error dynamics, the desired stroke and the composite controller.
excavator_add_gtest(test_gain_design SOURCES test_gain_design.cpp LIBS excavator_config_file LABELS unit)
excavator_add_gtest(test_error_dynamics SOURCES test_error_dynamics.cpp LIBS excavator_firmware LABELS unit)
excavator_add_gtest(test_desired_trajectory SOURCES test_desired_trajectory.cpp LIBS excavator_config_file LABELS unit)
excavator_add_gtest(test_digging_controller SOURCES test_digging_controller.cpp LIBS excavator_config_file LABELS unit)
# The robust law's parts (docs/CONTROL.md, "The robust law").
excavator_add_gtest(test_sampled_data_design SOURCES test_sampled_data_design.cpp LIBS excavator_firmware LABELS unit)
excavator_add_gtest(test_lag_compensator SOURCES test_lag_compensator.cpp LIBS excavator_firmware LABELS unit)
excavator_add_gtest(test_velocity_observer SOURCES test_velocity_observer.cpp LIBS excavator_firmware LABELS unit)
excavator_add_gtest(test_robust_law_config SOURCES test_robust_law_config.cpp LIBS excavator_config_file LABELS unit)
