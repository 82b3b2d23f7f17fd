# libFuzzer targets (PATHWARP_BUILD_FUZZERS, clang): the readers of
# scenarios, plans, baselines and batch summaries, and mesh import (OBJ, STL, PLY) with the
# footprint. Seeds: tests/fuzz/corpus/<target>/. CTest label `fuzz` runs
# each target for a fixed number of inputs from a fixed seed
# (PATHWARP_FUZZ_SEED): the same inputs on every machine, so that CI's
# verdict is the one measured here, about 25 s each on a loaded 2-core
# machine, with PATHWARP_FUZZ_SECONDS as a cap on slower ones. The long,
# randomly seeded runs that look for new crashes are tools/fuzz_long.sh's
# (docs/reliability.md). New inputs go to the build folder, never into the
# committed seeds; a crash is written there as crash-*.
# Inputs are at most 4 KiB (-max_len): enough for every format's structure,
# small enough for thousands of executions a second (docs/reliability.md).
set(PATHWARP_FUZZ_SECONDS 60 CACHE STRING "Most seconds per fuzz target in the CTest label fuzz")
set(PATHWARP_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed of the CTest label fuzz")
set(PATHWARP_FUZZ_MAX_LEN 4096 CACHE STRING "Largest fuzz input (bytes), libFuzzer -max_len")

# pathwarp_add_fuzzer(name source lib corpus runs [libFuzzer flags...])
function(pathwarp_add_fuzzer name source lib corpus runs)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${lib})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  pathwarp_warnings(${name})
  set(work ${PROJECT_BINARY_DIR}/fuzz/${name})
  file(MAKE_DIRECTORY ${work}/corpus)
  set(dict_args)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${corpus}.dict)
    set(dict_args -dict=${CMAKE_CURRENT_SOURCE_DIR}/${corpus}.dict)
  endif()
  add_test(NAME ${name}
    COMMAND ${name} -seed=${PATHWARP_FUZZ_SEED} -runs=${runs}
            -max_total_time=${PATHWARP_FUZZ_SECONDS} -timeout=20 -rss_limit_mb=2560
            -max_len=${PATHWARP_FUZZ_MAX_LEN} -print_final_stats=1 -artifact_prefix=${work}/ ${dict_args}
            ${ARGN}
            ${work}/corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  set_tests_properties(${name} PROPERTIES LABELS fuzz
    TIMEOUT 300 ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tools/sanitizers/lsan.supp;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endfunction()

# runs: inputs per target, about 25 s each with the whole suite running
# beside it on 2 cores (10 s measured: scenario 20 000, plan_json 50 000,
# baseline_json 59 000, mesh_stl 28 000, mesh_ply 38 000; mesh_obj 25 000 since our
# OBJ reader, 650 through assimp's; summary_json: 100 000 in 16 s on an idle machine)
pathwarp_add_fuzzer(fuzz_scenario fuzz_scenario.cc pathwarp::tools scenario 50000)
pathwarp_add_fuzzer(fuzz_plan_json fuzz_plan_json.cc pathwarp::tools plan_json 120000)
pathwarp_add_fuzzer(fuzz_baseline_json fuzz_baseline_json.cc pathwarp::tools baseline_json 140000)
pathwarp_add_fuzzer(fuzz_summary_json fuzz_summary_json.cc pathwarp::tools summary_json 100000)
if(PATHWARP_BUILD_SIM)
  foreach(format obj stl ply)
    set(runs 90000)
    if(format STREQUAL "stl")
      set(runs 70000)
    elseif(format STREQUAL "obj")
      set(runs 50000)
    endif()
    pathwarp_add_fuzzer(fuzz_mesh_${format} fuzz_mesh.cc pathwarp::sim mesh_${format} ${runs})
    target_compile_definitions(fuzz_mesh_${format} PRIVATE
      PATHWARP_FUZZ_MESH_EXTENSION=".${format}")
  endforeach()
endif()
