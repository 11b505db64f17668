# The architecture's own checks (docs/ARCHITECTURE.md): every dependency points down the layers,
# the firmware library calls nothing of an OS, and the firmware passes .clang-tidy. Each check
# has a twin that plants what it must catch and fails if the check stops catching it.

# The include graph and the CMake link graph against the layer table of check_layers.py.
add_test(NAME architecture_layers
  COMMAND "${EXCAVATOR_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py" --root "${PROJECT_SOURCE_DIR}")
# The same checker on fixtures/, a small tree with upward includes and links planted in it.
add_test(NAME architecture_layers_catch_upward_includes
  COMMAND "${EXCAVATOR_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/test_check_layers_catches.py")
set_tests_properties(architecture_layers architecture_layers_catch_upward_includes PROPERTIES
  LABELS unit TIMEOUT 60)

# The firmware library (model, control, app, config) references nothing outside itself but the
# C maths library and the copies the compiler emits: no clock, no read/write, no thread, no
# printf, no file, no allocator, no exception runtime. It allocates nothing at all today, not
# even at initialisation (std::vector and the TOML loader live in excavator_config_file and
# excavator_program_support), so no operator new is allowed anywhere.
#
# The set that `nm -u` of the Release archive shows today (GCC 12, x86-64):
set(firmware_libm_symbols
  acos atan2 cos exp fmod llround log lround pow round sin sincos sqrt)
set(firmware_allowed_symbols
  ${firmware_libm_symbols}
  # GCC may emit these for aggregate copies and zero-initialisation even at -ffreestanding.
  memcpy memset memmove)
set(firmware_allowed_in_objects
  # parse_scenario() compares a scenario name at start-up: a pure C-library function with no
  # OS call (newlib and picolibc have it), and allowed in that object only.
  dig_configuration.cpp.o:strcmp)
set(archive_check_arguments --nm "${CMAKE_NM}")
foreach(symbol IN LISTS firmware_allowed_symbols)
  list(APPEND archive_check_arguments --allow ${symbol})
endforeach()
foreach(pair IN LISTS firmware_allowed_in_objects)
  list(APPEND archive_check_arguments --allow-in ${pair})
endforeach()

# Only where the objects are those that ship: an unoptimised build keeps Eigen's unused
# dynamic-size paths (aligned_malloc, std::bad_alloc) and assert()'s __assert_fail in the
# objects, and the sanitizers add their runtime's calls.
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
if(build_type_upper MATCHES "^(RELEASE|RELWITHDEBINFO|MINSIZEREL)$" AND NOT EXCAVATOR_SANITIZE)
  add_test(NAME firmware_library_is_os_free
    COMMAND "${EXCAVATOR_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/check_archive_symbols.py"
            ${archive_check_arguments} --archive $<TARGET_FILE:excavator_firmware>)
  # The same list on the OS-services library must fail, naming its clock, read and throw.
  add_test(NAME firmware_library_check_catches_os_calls
    COMMAND "${EXCAVATOR_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/check_archive_symbols.py"
            ${archive_check_arguments} --archive $<TARGET_FILE:excavator_hal_os>
            --expect-violations clock_gettime,read,__cxa_throw)
  set_tests_properties(firmware_library_is_os_free firmware_library_check_catches_os_calls PROPERTIES
    LABELS unit TIMEOUT 60)
endif()

# .clang-tidy on the firmware's sources with this build's compile_commands.json; any warning
# fails. Registered where clang-tidy is installed (Debian's clang-tidy, tools/install-deps).
find_program(EXCAVATOR_CLANG_TIDY NAMES clang-tidy-14 clang-tidy
             DOC "clang-tidy for the firmware's static checks (.clang-tidy)")
if(EXCAVATOR_CLANG_TIDY AND CMAKE_EXPORT_COMPILE_COMMANDS)
  add_test(NAME clang_tidy_firmware
    COMMAND "${EXCAVATOR_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/run_clang_tidy.py"
            --clang-tidy "${EXCAVATOR_CLANG_TIDY}" --build-dir "${CMAKE_BINARY_DIR}"
            --root "${PROJECT_SOURCE_DIR}" --jobs 2
            firmware/model firmware/control firmware/app firmware/config)
  # 170-210 s of CPU: about a minute and a half on two idle cores, longer on a loaded machine.
  # It keeps both cores busy, so `ctest -j2` runs nothing beside it.
  set_tests_properties(clang_tidy_firmware PROPERTIES LABELS unit TIMEOUT 900 PROCESSORS 2)

  # The same run on fixtures/tidy, a file with planted findings and a compile database of its
  # own: passes only if .clang-tidy reports each of them.
  set(tidy_fixture "${CMAKE_CURRENT_SOURCE_DIR}/fixtures/tidy/planted_findings.cpp")
  set(tidy_fixture_build "${CMAKE_CURRENT_BINARY_DIR}/tidy_fixture")
  file(WRITE "${tidy_fixture_build}/compile_commands.json"
       "[{\"directory\": \"${tidy_fixture_build}\", \"file\": \"${tidy_fixture}\",\n"
       "  \"command\": \"${CMAKE_CXX_COMPILER} -std=c++20 -c ${tidy_fixture}\"}]\n")
  add_test(NAME clang_tidy_catches_planted_findings
    COMMAND "${EXCAVATOR_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/run_clang_tidy.py"
            --clang-tidy "${EXCAVATOR_CLANG_TIDY}" --build-dir "${tidy_fixture_build}"
            --root "${CMAKE_CURRENT_SOURCE_DIR}/fixtures" --jobs 1
            --expect-findings modernize-use-nodiscard,bugprone-suspicious-semicolon,bugprone-use-after-move
            tidy)
  set_tests_properties(clang_tidy_catches_planted_findings PROPERTIES LABELS unit TIMEOUT 120)
endif()

# Every ctest name says what it tests: no parameterised test named by its index or by the bytes
# of its parameter (each INSTANTIATE_TEST_SUITE_P has a name generator).
add_test(NAME architecture_test_names_are_readable
  COMMAND "${EXCAVATOR_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/check_test_names.py"
          --ctest "${CMAKE_CTEST_COMMAND}" --build-dir "${CMAKE_BINARY_DIR}")
set_tests_properties(architecture_test_names_are_readable PROPERTIES LABELS unit TIMEOUT 60)

# The tree's C++ layout is .clang-format's (one style, applied to every file).
find_program(EXCAVATOR_CLANG_FORMAT NAMES clang-format-14 clang-format DOC "clang-format for the layout check")
if(EXCAVATOR_CLANG_FORMAT)
  add_test(NAME style_clang_format
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_formatting.sh" "${PROJECT_SOURCE_DIR}" "${EXCAVATOR_CLANG_FORMAT}")
  set_tests_properties(style_clang_format PROPERTIES LABELS unit TIMEOUT 120)
endif()
