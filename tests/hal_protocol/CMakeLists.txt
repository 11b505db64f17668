# Tests of hal/protocol: the generated codec against the DBC (read at test time by an
# independent reader), CRC-8 SAE J1850 and the E2E scheme, the receivers' decision tables, the
# generator's refusals, the protocol document, the cross-compilers and the library's purity.

# A second, test-only DBC holds every codec feature hal/excavator.dbc does not use; its codec is
# generated like the real one, into its own namespace.
set(features_dbc "${CMAKE_CURRENT_SOURCE_DIR}/codec_features.dbc")
set(features_header "${CMAKE_CURRENT_BINARY_DIR}/generated/codec_features_messages.hpp")
add_custom_command(
  OUTPUT "${features_header}"
  COMMAND "${EXCAVATOR_PYTHON3}" "${EXCAVATOR_DBC_CODEGEN}" "${features_dbc}"
          --header "${features_header}" --namespace hal_protocol_test::features
  DEPENDS "${features_dbc}" "${EXCAVATOR_DBC_CODEGEN}"
  COMMENT "Generating the codec of tests/hal_protocol/codec_features.dbc"
  VERBATIM)
# For the other users of that codec (tests/fuzz): the target that makes it, and where it is.
add_custom_target(hal_protocol_features_codec DEPENDS "${features_header}")
set(EXCAVATOR_FEATURES_CODEC_DIR "${CMAKE_CURRENT_BINARY_DIR}/generated" CACHE INTERNAL
    "Folder of the generated codec of tests/hal_protocol/codec_features.dbc")

# The independent DBC reader and the bit-by-bit reference packer.
add_library(hal_protocol_test_support STATIC dbc_reader.cpp reference_codec.cpp)
target_include_directories(hal_protocol_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_features(hal_protocol_test_support PUBLIC cxx_std_20)
excavator_target_defaults(hal_protocol_test_support)

set(dbc_paths
  EXCAVATOR_DBC_PATH="${EXCAVATOR_DBC}"
  CODEC_FEATURES_DBC_PATH="${features_dbc}")

excavator_add_gtest(hal_protocol_codec_test
  SOURCES codec_conformance_test.cpp codec_worked_example_test.cpp "${features_header}"
  LIBS excavator_protocol hal_protocol_test_support
  LABELS unit)
target_compile_definitions(hal_protocol_codec_test PRIVATE ${dbc_paths})
target_include_directories(hal_protocol_codec_test PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")

excavator_add_gtest(hal_protocol_e2e_test
  SOURCES crc8_sae_j1850_test.cpp e2e_crc_test.cpp e2e_receiver_test.cpp message_receiver_test.cpp
  LIBS excavator_protocol hal_protocol_test_support
  LABELS unit)
target_compile_definitions(hal_protocol_e2e_test PRIVATE ${dbc_paths})

excavator_add_gtest(hal_protocol_fits_machine_test
  SOURCES protocol_fits_machine_test.cpp
  LIBS excavator_protocol excavator_config_file excavator_firmware
  LABELS unit)

excavator_add_gtest(hal_protocol_allocation_test
  SOURCES protocol_allocation_test.cpp
  LIBS excavator_protocol excavator_allocation_counter
  LABELS unit)

# The generator refuses what the codec cannot honour (exit 2, file:line), keeps the document
# honest, and enforces the bus-load budget.
add_test(NAME hal_protocol_codegen
  COMMAND "${EXCAVATOR_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/test_dbc_codegen.py")
set_tests_properties(hal_protocol_codegen PROPERTIES
  ENVIRONMENT "DBC_CODEGEN=${EXCAVATOR_DBC_CODEGEN};EXCAVATOR_DBC=${EXCAVATOR_DBC};PROTOCOL_DOC=${PROJECT_SOURCE_DIR}/docs/PROTOCOL.md"
  LABELS unit
  TIMEOUT 120)

# The bus-log viewer of docs/PROTOCOL.md (excavator-trace) decodes the hand-computed frames to
# their values, judges E2E as the firmware does, and counts bits and bus load exactly. A host
# program: not in a cross build (tools/ builds it for the target there).
if(TARGET excavator-trace AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME hal_protocol_excavator_trace
    COMMAND "${EXCAVATOR_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/test_excavator_trace.py")
  set_tests_properties(hal_protocol_excavator_trace PROPERTIES
    ENVIRONMENT "EXCAVATOR_TRACE=$<TARGET_FILE:excavator-trace>"
    LABELS unit
    TIMEOUT 120)
endif()

# docs/PROTOCOL.md's generated sections (frame table, value tables, bus load) are those the
# DBC implies, every fault code has a documented reaction, and the real-time bus load with
# worst-case bit stuffing stays within the 40 % budget of docs/PROTOCOL.md (Bus load).
add_test(NAME hal_protocol_doc_matches_dbc
  COMMAND "${EXCAVATOR_PYTHON3}" "${EXCAVATOR_DBC_CODEGEN}" "${EXCAVATOR_DBC}"
          --check-doc "${PROJECT_SOURCE_DIR}/docs/PROTOCOL.md" --max-load-percent 40)
set_tests_properties(hal_protocol_doc_matches_dbc PROPERTIES LABELS unit)

# The library is OS-free: its object code needs nothing from outside itself (no libc, no
# allocator, no exception runtime), so it links into bare-metal firmware as it is.
add_test(NAME hal_protocol_library_is_os_free
  COMMAND "${CMAKE_COMMAND}" -DNM=${CMAKE_NM} -DARCHIVE=$<TARGET_FILE:excavator_protocol>
          -P "${CMAKE_CURRENT_SOURCE_DIR}/check_self_contained_archive.cmake")
set_tests_properties(hal_protocol_library_is_os_free PROPERTIES LABELS unit)

# The codec (generated header, support headers, sources) compiles for the ARM targets with the
# project's warnings as errors, without exceptions or RTTI. Registered where the Debian cross
# compilers are installed (tools/install-deps --cross).
foreach(triple arm-linux-gnueabihf aarch64-linux-gnu)
  find_program(EXCAVATOR_CXX_${triple} ${triple}-g++)
  if(EXCAVATOR_CXX_${triple})
    add_test(NAME hal_protocol_compiles_for_${triple}
      COMMAND "${EXCAVATOR_CXX_${triple}}" -std=c++20 -fsyntax-only -Werror
              -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wdouble-promotion
              -ffp-contract=off -fno-exceptions -fno-rtti
              -I "${PROJECT_SOURCE_DIR}" -I "$<TARGET_PROPERTY:excavator_protocol,BINARY_DIR>/generated"
              "${PROJECT_SOURCE_DIR}/hal/protocol/crc8_sae_j1850.cpp"
              "${PROJECT_SOURCE_DIR}/hal/protocol/e2e_frame.cpp"
              "${PROJECT_SOURCE_DIR}/hal/protocol/e2e_receiver.cpp"
              "${PROJECT_SOURCE_DIR}/hal/protocol/excavator_messages_invariants.cpp"
              "${CMAKE_CURRENT_SOURCE_DIR}/codec_instantiation.cpp")
    set_tests_properties(hal_protocol_compiles_for_${triple} PROPERTIES LABELS "unit;cross")
  endif()
endforeach()
