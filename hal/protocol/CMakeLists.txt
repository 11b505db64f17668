# hal/protocol: the bus protocol. hal/excavator.dbc is the single source of truth; the codec
# header is generated from it at build time (never checked in), so a change of the DBC or of
# the generator regenerates it and rebuilds everything that uses it.
#
# excavator_protocol is OS-free and allocation-free (no system headers, no heap, no
# exceptions thrown): the same library runs on the ARM target, the plant simulator and the tests.

set(EXCAVATOR_PYTHON3 /usr/bin/python3 CACHE FILEPATH
    "Python 3 that runs build-time generators (Debian's, standard library only)")

set(EXCAVATOR_DBC "${PROJECT_SOURCE_DIR}/hal/excavator.dbc" CACHE INTERNAL
    "The bus protocol (DBC), single source of truth")
set(EXCAVATOR_DBC_CODEGEN "${PROJECT_SOURCE_DIR}/hal/codegen/dbc_codegen.py" CACHE INTERNAL
    "DBC -> C++ codec, bus-load table and doc sections")

set(generated_include_dir "${CMAKE_CURRENT_BINARY_DIR}/generated")
set(generated_header "${generated_include_dir}/hal/protocol/excavator_messages.hpp")

add_custom_command(
  OUTPUT "${generated_header}"
  COMMAND "${EXCAVATOR_PYTHON3}" "${EXCAVATOR_DBC_CODEGEN}" "${EXCAVATOR_DBC}"
          --header "${generated_header}" --namespace hal::protocol
  DEPENDS "${EXCAVATOR_DBC}" "${EXCAVATOR_DBC_CODEGEN}"
  COMMENT "Generating hal/protocol/excavator_messages.hpp from hal/excavator.dbc"
  VERBATIM)

add_library(excavator_protocol STATIC
  crc8_sae_j1850.cpp
  e2e_frame.cpp
  e2e_receiver.cpp
  excavator_messages_invariants.cpp
  "${generated_header}")
# BUILD_INTERFACE: installed, the headers (generated one included) are found where
# cmake/ExcavatorInstall.cmake puts them.
target_include_directories(excavator_protocol PUBLIC
  "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>"
  "$<BUILD_INTERFACE:${generated_include_dir}>")
target_compile_features(excavator_protocol PUBLIC cxx_std_20)
excavator_target_defaults(excavator_protocol)

# `cmake --build <dir> --target protocol_doc_update` rewrites the generated sections of
# docs/PROTOCOL.md after a DBC change (the test hal_protocol_doc_matches_dbc fails until then).
add_custom_target(protocol_doc_update
  COMMAND "${EXCAVATOR_PYTHON3}" "${EXCAVATOR_DBC_CODEGEN}" "${EXCAVATOR_DBC}"
          --update-doc "${PROJECT_SOURCE_DIR}/docs/PROTOCOL.md"
  COMMENT "Updating the generated sections of docs/PROTOCOL.md from hal/excavator.dbc"
  VERBATIM)
