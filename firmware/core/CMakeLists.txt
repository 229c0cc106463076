# firmware/core — the exploration core: C99, integer only, no heap, no platform headers.
#
# explore_add_core(NAME [CONFIG_FILE file.h]) makes one build of the core; the default one is
# explore_core, and the tests add one with a small configuration (tests/core/test_config.h) so
# that "full" is cheap to reach.
set(EXPLORE_CORE_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")

function(explore_add_core name)
  cmake_parse_arguments(arg "" "CONFIG_FILE" "" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${EXPLORE_CORE_DIR}/src/*.c)
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${EXPLORE_CORE_DIR}/include PRIVATE ${EXPLORE_CORE_DIR}/src)
  target_link_libraries(${name} PRIVATE explore_warnings)
  # Freestanding code: no builtins that assume a hosted libc beyond <string.h>.
  target_compile_options(${name} PRIVATE -ffreestanding -Wdouble-promotion -Wfloat-equal)
  if(arg_CONFIG_FILE)
    get_filename_component(_dir ${arg_CONFIG_FILE} DIRECTORY)
    get_filename_component(_file ${arg_CONFIG_FILE} NAME)
    target_include_directories(${name} PUBLIC ${_dir})
    target_compile_definitions(${name} PUBLIC "EXPLORE_CONFIG_FILE=\"${_file}\"")
  endif()
endfunction()

explore_add_core(explore_core)

if(CMAKE_CROSSCOMPILING)
  # Print the core's footprint on every build (text = code + constants, bss = static state).
  add_custom_command(TARGET explore_core POST_BUILD
    COMMAND ${CMAKE_SIZE} -t $<TARGET_FILE:explore_core>
    COMMENT "arm-none-eabi-size of the core (${EXPLORE_CPU}):"
    VERBATIM)
endif()
