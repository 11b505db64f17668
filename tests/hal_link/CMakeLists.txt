# Unit tests of hal/link: ControllerLink and PlantLink over the in-process virtual bus, with the
# fake loop clock of tests/support.
excavator_add_gtest(test_hal_link SOURCES controller_link_test.cpp plant_link_test.cpp
                    LIBS excavator_hal_link excavator_test_ports LABELS unit)
