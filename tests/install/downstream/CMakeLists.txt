# A project outside this tree that uses the installed controller core, as a downstream user
# would: find_package(Excavator) from CMAKE_PREFIX_PATH, nothing from the source tree.
# Built and run by tests/install/install_test.py.
cmake_minimum_required(VERSION 3.25)
project(excavator_downstream LANGUAGES CXX)

find_package(Excavator 0.1 REQUIRED)

add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE Excavator::firmware Excavator::protocol)
# The installed libraries are built without contraction (cmake/ExcavatorWarnings.cmake).
target_compile_options(downstream PRIVATE -ffp-contract=off -Wall -Wextra -Werror)

# Every installed header compiles on its own against the installed set: none needs a file
# the package does not ship.
file(GLOB_RECURSE installed_headers RELATIVE "${Excavator_INCLUDE_DIR}" "${Excavator_INCLUDE_DIR}/*.hpp")
if(NOT installed_headers)
  message(FATAL_ERROR "no headers under Excavator_INCLUDE_DIR='${Excavator_INCLUDE_DIR}'")
endif()
set(header_sources "")
foreach(header IN LISTS installed_headers)
  string(MAKE_C_IDENTIFIER "${header}" name)
  set(source "${CMAKE_CURRENT_BINARY_DIR}/headers/${name}.cpp")
  file(CONFIGURE OUTPUT "${source}" CONTENT "#include \"${header}\"\n")
  list(APPEND header_sources "${source}")
endforeach()
add_library(installed_headers_compile OBJECT ${header_sources})
target_link_libraries(installed_headers_compile PRIVATE Excavator::firmware Excavator::protocol)
target_compile_options(installed_headers_compile PRIVATE -Wall -Wextra -Werror)
add_dependencies(downstream installed_headers_compile)
