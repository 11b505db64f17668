# cmake -DNM=<nm> -DARCHIVE=<lib.a> -P check_self_contained_archive.cmake
#
# Fails unless every symbol the archive's objects reference is defined by the archive itself:
# no libc, no operator new/malloc, no exception or RTTI runtime, no OS call. A few compiler
# helpers that freestanding targets provide anyway are allowed.
cmake_minimum_required(VERSION 3.25)
if(NOT NM OR NOT ARCHIVE)
  message(FATAL_ERROR "usage: cmake -DNM=<nm> -DARCHIVE=<lib.a> -P ${CMAKE_CURRENT_LIST_FILE}")
endif()
execute_process(COMMAND "${NM}" --format=posix "${ARCHIVE}"
  OUTPUT_VARIABLE listing RESULT_VARIABLE status ERROR_VARIABLE errors)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${NM} failed on ${ARCHIVE}: ${errors}")
endif()

# memcpy/memset/memmove: GCC may emit them for aggregate copies even with -ffreestanding.
set(allowed memcpy memset memmove)
set(defined "")
set(undefined "")
string(REPLACE "\n" ";" lines "${listing}")
foreach(line IN LISTS lines)
  if(line MATCHES "^([^ ]+) ([A-Za-z]) ")
    if(CMAKE_MATCH_2 STREQUAL "U")
      list(APPEND undefined "${CMAKE_MATCH_1}")
    else()
      list(APPEND defined "${CMAKE_MATCH_1}")
    endif()
  endif()
endforeach()

set(external "")
foreach(symbol IN LISTS undefined)
  if(NOT symbol IN_LIST defined AND NOT symbol IN_LIST allowed)
    list(APPEND external "${symbol}")
  endif()
endforeach()
list(REMOVE_DUPLICATES external)
if(external)
  string(REPLACE ";" "\n  " external_text "${external}")
  message(FATAL_ERROR "${ARCHIVE} needs symbols from outside itself (OS, libc, allocator or "
                      "C++ runtime):\n  ${external_text}")
endif()
list(LENGTH defined defined_count)
if(defined_count EQUAL 0)
  message(FATAL_ERROR "${ARCHIVE}: nm listed no symbols at all; nothing was checked")
endif()
message(STATUS "${ARCHIVE}: ${defined_count} symbols, all references resolved inside")
