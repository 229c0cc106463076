# tests/fuzz/instrument.cmake — with EXPLORE_FUZZ, everything the build compiles carries
# libFuzzer's coverage instrumentation and the sanitizers (AddressSanitizer,
# UndefinedBehaviorSanitizer; the first error stops the run), so the fuzzer sees the code under
# test, not only its own target. Included by the top-level CMakeLists.txt before any target;
# tests/fuzz adds libFuzzer's main to the fuzz targets themselves (-fsanitize=fuzzer).
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR
    "EXPLORE_FUZZ needs clang (libFuzzer): configure with -DCMAKE_C_COMPILER=clang "
    "-DCMAKE_CXX_COMPILER=clang++ (tools/bootstrap installs it; tools/fuzz does all of this).")
endif()
if(EXPLORE_SANITIZE)
  message(FATAL_ERROR "EXPLORE_FUZZ already builds with the sanitizers: leave EXPLORE_SANITIZE off.")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                    -fno-omit-frame-pointer -g)
add_link_options(-fsanitize=address,undefined)
