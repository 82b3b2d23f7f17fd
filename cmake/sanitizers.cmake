# PATHWARP_SANITIZE: every target with AddressSanitizer and
# UndefinedBehaviorSanitizer (any undefined behaviour aborts).
# PATHWARP_BUILD_FUZZERS: the same, plus libFuzzer's coverage instrumentation
# (clang only), and the fuzz targets of tests/fuzz.
if(PATHWARP_SANITIZE OR PATHWARP_BUILD_FUZZERS)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PATHWARP_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PATHWARP_BUILD_FUZZERS needs clang (libFuzzer): "
                        "cmake -DCMAKE_CXX_COMPILER=clang++ ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
