# Teach and repeat (docs/TEACH_AND_REPEAT.md): the operator script, the operator assist, the
# taught plan and its file; and one dig taught and repeated over the bus (tools/teach-and-repeat).
excavator_add_gtest(test_operator_script SOURCES test_operator_script.cpp LIBS excavator_teleop LABELS unit)
target_compile_definitions(test_operator_script PRIVATE EXCAVATOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
excavator_add_gtest(test_operator_assist SOURCES test_operator_assist.cpp
                    LIBS excavator_teleop excavator_plant excavator_config_file LABELS unit)
excavator_add_gtest(test_taught_plan SOURCES test_taught_plan.cpp LIBS excavator_taught_plan excavator_config_file
                    LABELS unit)
excavator_add_gtest(test_taught_plan_file SOURCES test_taught_plan_file.cpp
                    LIBS excavator_program_support excavator_config_file LABELS unit)

if(NOT CMAKE_CROSSCOMPILING)
  # The whole of it in lockstep inside tools/vcan-sandbox (which tools/teach-and-repeat starts).
  add_test(NAME hil_teach_and_repeat
    COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/teach_and_repeat_case.py"
            --bin "$<TARGET_FILE_DIR:excavator-controller>" --work "${CMAKE_CURRENT_BINARY_DIR}/run")
  set_tests_properties(hil_teach_and_repeat PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 300)
endif()
