find_package(GTest REQUIRED)
include(GoogleTest)

# one test executable per *_test.cc; planner tests link only the planner
function(pathwarp_add_tests dir lib)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cc)
  foreach(src ${srcs})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE ${lib} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE
      PATHWARP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PATHWARP_BINARY_DIR="${PROJECT_BINARY_DIR}")
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    pathwarp_warnings(${name})
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      PROPERTIES LABELS ${dir} DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

pathwarp_add_tests(planner pathwarp::planner)
pathwarp_add_tests(tools pathwarp::tools)
if(PATHWARP_BUILD_SIM)
  pathwarp_add_tests(sim pathwarp::tools)
endif()

# Reeds-Shepp distances against OMPL's (Debian's libompl-dev, installed by
# tools/setup.sh): a program of its own, so that the planner stays OMPL-free.
# Debian's omplConfig.cmake lists Boost .so links of -dev packages that
# libompl-dev does not pull in; libompl.so names its runtime Boost libraries
# itself, so links that are absent are left out (as in benchmarks/)
find_package(ompl REQUIRED)
set(PATHWARP_TEST_OMPL_LIBRARIES "")
foreach(lib ${OMPL_LIBRARIES})
  if(IS_ABSOLUTE "${lib}" AND NOT EXISTS "${lib}")
    continue()
  endif()
  list(APPEND PATHWARP_TEST_OMPL_LIBRARIES "${lib}")
endforeach()
add_executable(reeds_shepp_ompl_test ${CMAKE_CURRENT_SOURCE_DIR}/ompl/reeds_shepp_ompl_test.cc)
target_include_directories(reeds_shepp_ompl_test SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(reeds_shepp_ompl_test PRIVATE
  pathwarp::planner ${PATHWARP_TEST_OMPL_LIBRARIES} GTest::gtest GTest::gtest_main)
pathwarp_warnings(reeds_shepp_ompl_test)
gtest_discover_tests(reeds_shepp_ompl_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  PROPERTIES LABELS planner DISCOVERY_TIMEOUT 60)

# regression: every scenario planned and replayed, compared with the committed
# baseline (tests/regression/baseline.json; from the source folder,
# `build/bin/pathwarp batch scenarios -j 2 --baseline tests/regression/baseline.json
# --update-baseline -o build/regression/update` rewrites it, keeping its
# tolerances: docs/testing.md); and the same
# comparison failing, naming the scenario and metric, for each deliberately
# broken tracking controller of tests/regression/mutation_test.cc
if(PATHWARP_BUILD_SIM)
  set(PATHWARP_BASELINE ${PROJECT_SOURCE_DIR}/tests/regression/baseline.json)
  add_test(NAME regression_scenarios
    COMMAND pathwarp batch ${PROJECT_SOURCE_DIR}/scenarios --baseline ${PATHWARP_BASELINE}
            -o ${PROJECT_BINARY_DIR}/regression/scenarios)
  set_tests_properties(regression_scenarios PROPERTIES LABELS regression TIMEOUT 900)
  pathwarp_add_tests(regression pathwarp::tools)
endif()

# a real single-node Slurm on localhost (slurm-wlm, munge; needs root): a
# 4-shard validation through tools/slurm/ equals the single-machine run
if(PATHWARP_BUILD_SIM)
  add_test(NAME slurm_validation
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm_validation PROPERTIES LABELS slurm TIMEOUT 600 RUN_SERIAL TRUE)
endif()

if(PATHWARP_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# the Python module's tests: pytest through CTest (label python)
if(TARGET pathwarp_python)
  set(PATHWARP_PYTHON_TEST_ENV
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "PATHWARP_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "PATHWARP_BIN=${PROJECT_BINARY_DIR}/bin/pathwarp"
    "MPLBACKEND=Agg")
  file(GLOB PATHWARP_PYTHON_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/tests/test_*.py)
  foreach(test ${PATHWARP_PYTHON_TESTS})
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python_${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${test}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_${name} PROPERTIES LABELS python TIMEOUT 600
      ENVIRONMENT "${PATHWARP_PYTHON_TEST_ENV}")
  endforeach()
  # the thread-pool measurement wants the cores free of our own tests
  if(TEST python_test_gil)
    set_tests_properties(python_test_gil PROPERTIES RUN_SERIAL TRUE)
  endif()
endif()

# the batch's HTML report in headless chromium (tests/report/; needs the
# Debian packages chromium and python3-pil, which tools/setup.sh installs)
if(PATHWARP_BUILD_SIM)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME report_in_browser
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/report/report_browser_test.py
            $<TARGET_FILE:pathwarp> ${PROJECT_SOURCE_DIR})
  set_tests_properties(report_in_browser PROPERTIES LABELS report TIMEOUT 600)
endif()

# find_package(pathwarp) from an installed tree, as a user's project does
# (the Python module too, when built: python/CMakeLists.txt)
set(PATHWARP_INSTALL_TEST_PYTHON "")
if(TARGET pathwarp_python)
  set(PATHWARP_INSTALL_TEST_PYTHON ${Python3_EXECUTABLE} ${PATHWARP_PYTHON_INSTALL_DIR})
endif()
add_test(NAME install_find_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${PATHWARP_INSTALL_TEST_PYTHON})
set_tests_properties(install_find_package PROPERTIES LABELS install TIMEOUT 300)
