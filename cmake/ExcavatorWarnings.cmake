# Project-wide compile options, applied per target through excavator_target_defaults().
#
# -ffp-contract=off: no fused multiply-add contraction, so that x86-64, aarch64 and
# armhf builds round the same way and the same inputs give the same frames.
add_library(excavator_options INTERFACE)
target_compile_options(excavator_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wdouble-promotion
  -ffp-contract=off)
if(EXCAVATOR_WERROR)
  target_compile_options(excavator_options INTERFACE -Werror)
endif()
# -fno-sanitize-recover: undefined behaviour ends the program (a failed test), not a line on
# stderr that a passing test would hide.
if(EXCAVATOR_SANITIZE)
  target_compile_options(excavator_options INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer)
  target_link_options(excavator_options INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
# The fuzzing build (tests/fuzz): every library carries libFuzzer's coverage instrumentation
# and the two sanitizers; only the harnesses link libFuzzer's main (-fsanitize=fuzzer). -O1 as
# libFuzzer's documentation advises: fast enough, and the stack traces stay readable.
if(EXCAVATOR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EXCAVATOR_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  target_compile_options(excavator_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g)
  target_link_options(excavator_options INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

function(excavator_target_defaults target)
  target_link_libraries(${target} PRIVATE excavator_options)
endfunction()
