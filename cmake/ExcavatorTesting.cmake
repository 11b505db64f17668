# excavator_add_gtest(NAME SOURCES src... [LIBS lib...] [LABELS label...])
# One line registers a GoogleTest binary with ctest (PX4-style helper).
function(excavator_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  excavator_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  # NO_PRETTY_VALUES: a parameterised test is named by its INSTANTIATE_TEST_SUITE_P name
  # generator alone (…/homogeneous_full), without CMake appending "  # GetParam() = …".
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES LABELS "${ARG_LABELS}")
endfunction()
