find_package(benchmark REQUIRED)

# the OMPL peer comparison (tools/bench.sh turns it on); Debian's libompl-dev
# provides omplConfig.cmake with OMPL_INCLUDE_DIRS / OMPL_LIBRARIES
if(PATHWARP_BUILD_OMPL_COMPARISON)
  find_package(ompl REQUIRED)
  # Debian's omplConfig.cmake lists the Boost .so links of the -dev packages,
  # which libompl-dev does not pull in; libompl.so names its runtime Boost
  # libraries itself, so links that are absent are left out
  set(PATHWARP_OMPL_LIBRARIES "")
  foreach(lib ${OMPL_LIBRARIES})
    if(IS_ABSOLUTE "${lib}" AND NOT EXISTS "${lib}")
      continue()
    endif()
    list(APPEND PATHWARP_OMPL_LIBRARIES "${lib}")
  endforeach()
  add_executable(pathwarp_ompl_comparison ${CMAKE_CURRENT_SOURCE_DIR}/ompl_comparison.cc)
  target_include_directories(pathwarp_ompl_comparison SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(pathwarp_ompl_comparison PRIVATE pathwarp::tools ${PATHWARP_OMPL_LIBRARIES})
  target_compile_definitions(pathwarp_ompl_comparison PRIVATE
    PATHWARP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  pathwarp_warnings(pathwarp_ompl_comparison)
endif()

# the randomized benchmark (issue 10): the problem generator and one solve as
# the benchmark counts it, shared by the runner, the OMPL side and the
# benchmark-sample test
add_library(pathwarp_problem_generator STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/problem_generator.cc ${CMAKE_CURRENT_SOURCE_DIR}/problem_solve.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/length_bound.cc)
target_include_directories(pathwarp_problem_generator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pathwarp_problem_generator PUBLIC pathwarp::planner)
pathwarp_warnings(pathwarp_problem_generator)
find_package(nlohmann_json 3 REQUIRED)
add_executable(pathwarp_random_bench ${CMAKE_CURRENT_SOURCE_DIR}/random_bench.cc)
target_link_libraries(pathwarp_random_bench PRIVATE pathwarp_problem_generator pathwarp::tools
  nlohmann_json::nlohmann_json)
pathwarp_warnings(pathwarp_random_bench)
# the optimization stage and the time schedule on the same problems (issue 14)
add_executable(pathwarp_optimizer_bench ${CMAKE_CURRENT_SOURCE_DIR}/optimizer_bench.cc)
target_link_libraries(pathwarp_optimizer_bench PRIVATE pathwarp_problem_generator pathwarp::tools)
pathwarp_warnings(pathwarp_optimizer_bench)
# a fixed sample of it through plan and replay (no timing; ctest -L benchmark-sample)
add_executable(benchmark_sample_test ${CMAKE_CURRENT_SOURCE_DIR}/benchmark_sample_test.cc)
target_link_libraries(benchmark_sample_test PRIVATE pathwarp_problem_generator pathwarp::tools
  GTest::gtest GTest::gtest_main)
pathwarp_warnings(benchmark_sample_test)
gtest_discover_tests(benchmark_sample_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  PROPERTIES LABELS benchmark-sample DISCOVERY_TIMEOUT 60)
# the optimizer bench's lower bound on the path length holds on random paths
add_executable(length_bound_test ${CMAKE_CURRENT_SOURCE_DIR}/length_bound_test.cc)
target_link_libraries(length_bound_test PRIVATE pathwarp_problem_generator GTest::gtest
  GTest::gtest_main)
pathwarp_warnings(length_bound_test)
gtest_discover_tests(length_bound_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DISCOVERY_TIMEOUT 60)
# OMPL on the same generated problems (tools/bench.sh turns it on)
if(PATHWARP_BUILD_OMPL_COMPARISON)
  add_executable(pathwarp_random_ompl ${CMAKE_CURRENT_SOURCE_DIR}/random_ompl.cc)
  target_include_directories(pathwarp_random_ompl SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(pathwarp_random_ompl PRIVATE pathwarp_problem_generator pathwarp::tools
    nlohmann_json::nlohmann_json ${PATHWARP_OMPL_LIBRARIES})
  pathwarp_warnings(pathwarp_random_ompl)
endif()

file(GLOB PATHWARP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
list(FILTER PATHWARP_BENCH_SOURCES EXCLUDE REGEX ".*/(random|optimizer)_bench\\.cc$")  # own mains
if(NOT PATHWARP_BENCH_SOURCES)
  return()
endif()
add_executable(pathwarp_bench ${PATHWARP_BENCH_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/bench_allocator.cc)
target_link_libraries(pathwarp_bench PRIVATE pathwarp::tools benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(pathwarp_bench PRIVATE PATHWARP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
