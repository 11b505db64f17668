# Unit tests of firmware/program, the start-up support every main() stands on.
excavator_add_gtest(test_json_writer SOURCES test_json_writer.cpp LIBS excavator_program_support LABELS unit)
excavator_add_gtest(test_json_reader SOURCES test_json_reader.cpp LIBS excavator_program_support LABELS unit)
excavator_add_gtest(test_dig_rehearsal SOURCES test_dig_rehearsal.cpp
                    LIBS excavator_program_support excavator_test_controller_rig LABELS unit)
