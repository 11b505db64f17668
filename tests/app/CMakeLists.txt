# Unit tests of firmware/app at its ports: DigControllerApp tick by tick and run_control_loop in
# both modes, on a fake clock with a scripted ControllerIo (tests/support).
excavator_add_gtest(test_app_dig_controller SOURCES dig_controller_app_test.cpp
                    LIBS excavator_test_controller_rig LABELS unit)
excavator_add_gtest(test_app_control_loop SOURCES control_loop_test.cpp
                    LIBS excavator_test_controller_rig LABELS unit)
