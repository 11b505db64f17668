# Unit tests of plant_sim's node loop at its ports: PlantNode with a scripted PlantIo and the
# fake clock and ticker of tests/support.
excavator_add_gtest(test_plant_node SOURCES plant_node_test.cpp
                    LIBS excavator_plant excavator_test_controller_rig LABELS unit)
