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
if(EXCAVATOR_SANITIZE)
  target_compile_options(excavator_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(excavator_options INTERFACE -fsanitize=address,undefined)
endif()

function(excavator_target_defaults target)
  target_link_libraries(${target} PRIVATE excavator_options)
endfunction()
