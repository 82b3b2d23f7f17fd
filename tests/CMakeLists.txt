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

if(PATHWARP_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
