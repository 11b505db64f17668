# Unit tests of firmware/model against the default excavator (config/default.toml): hand-computed
# values, finite differences and physical invariants. One binary per concept.
excavator_add_gtest(test_kinematics SOURCES test_kinematics.cpp LIBS excavator_config_file LABELS unit)
excavator_add_gtest(test_dynamics SOURCES test_dynamics.cpp LIBS excavator_config_file LABELS unit)
excavator_add_gtest(test_configuration_trig SOURCES test_configuration_trig.cpp LIBS excavator_config_file LABELS unit)
excavator_add_gtest(test_positive_definite_solve SOURCES test_positive_definite_solve.cpp LIBS excavator_config_file
  LABELS unit)
excavator_add_gtest(test_energy_conservation SOURCES test_energy_conservation.cpp
  LIBS excavator_plant excavator_config_file LABELS unit)
excavator_add_gtest(test_hydraulic_cylinders SOURCES test_hydraulic_cylinders.cpp LIBS excavator_config_file LABELS unit)
excavator_add_gtest(test_soil_reaction SOURCES test_soil_reaction.cpp LIBS excavator_config_file LABELS unit)
excavator_add_gtest(test_force_sensor_frame SOURCES test_force_sensor_frame.cpp LIBS excavator_config_file LABELS unit)
