# firmware/core — the exploration core: C99, integer only, no heap, no platform headers.
add_library(explore_core STATIC
  src/status.c
  src/trig.c
  src/interval.c
  src/explorer.c)
target_include_directories(explore_core PUBLIC include PRIVATE src)
target_link_libraries(explore_core PRIVATE explore_warnings)
# The core is freestanding code: no builtins that assume a hosted libc beyond <string.h>.
target_compile_options(explore_core PRIVATE -ffreestanding -Wdouble-promotion -Wfloat-equal)

if(CMAKE_CROSSCOMPILING)
  # Print the core's footprint on every build (text = code + constants, bss = static state).
  add_custom_command(TARGET explore_core POST_BUILD
    COMMAND ${CMAKE_SIZE} -t $<TARGET_FILE:explore_core>
    COMMENT "arm-none-eabi-size of the core (${EXPLORE_CPU}):"
    VERBATIM)
endif()
