cmake_minimum_required(VERSION 3.22)
project(pathwarp VERSION 0.1.0 LANGUAGES CXX)

# pathwarp: path-space motion planning for wheeled vehicles with trailers
# (Divelbiss & Wen 1997), MuJoCo replay, off-screen rendering.

option(PATHWARP_BUILD_TESTS "Build the unit and regression tests" ON)
option(PATHWARP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PATHWARP_BUILD_SIM "Build the MuJoCo replay library (sim)" ON)
option(PATHWARP_BUILD_OMPL_COMPARISON "Build the OMPL peer comparison" OFF)
option(PATHWARP_BUILD_PYTHON "Build the Python module (pybind11; needs the sim library)" ON)
option(PATHWARP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PATHWARP_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang; implies sanitizers)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# warnings for our own targets
function(pathwarp_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

include(cmake/sanitizers.cmake)

add_subdirectory(planner)
if(PATHWARP_BUILD_SIM)
  add_subdirectory(sim)
endif()
add_subdirectory(tools)
if(PATHWARP_BUILD_PYTHON AND PATHWARP_BUILD_SIM)
  add_subdirectory(python)
endif()

if(PATHWARP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PATHWARP_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

# install / export so that other projects can find_package(pathwarp)
include(CMakePackageConfigHelpers)
install(EXPORT pathwarpTargets NAMESPACE pathwarp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pathwarp)
configure_package_config_file(cmake/pathwarpConfig.cmake.in
  ${PROJECT_BINARY_DIR}/pathwarpConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pathwarp)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pathwarpConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pathwarpConfig.cmake ${PROJECT_BINARY_DIR}/pathwarpConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pathwarp)
