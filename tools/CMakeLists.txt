# pathwarp::tools: file formats (YAML scenarios, plan/report JSON, figures) and
# the command-line front end. Depends on planner (and sim when built).
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# output files: OutputError, interruption without half-written files (SIGINT/SIGTERM); used by sim too
add_library(pathwarp_output STATIC ${CMAKE_CURRENT_SOURCE_DIR}/output/output_file.cc)
target_include_directories(pathwarp_output PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/output/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(pathwarp_output PROPERTIES EXPORT_NAME output OUTPUT_NAME pathwarp_output)
pathwarp_warnings(pathwarp_output)
# installed with the first library that needs it: sim when it is built, else tools
if(TARGET pathwarp_sim)
  get_target_property(_pathwarp_sim_type pathwarp_sim TYPE)
endif()
if(_pathwarp_sim_type STREQUAL "STATIC_LIBRARY" OR _pathwarp_sim_type STREQUAL "SHARED_LIBRARY")
  set(_pathwarp_output_export pathwarpSimTargets)
else()
  set(_pathwarp_output_export pathwarpToolsTargets)
endif()
install(TARGETS pathwarp_output EXPORT ${_pathwarp_output_export}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY output/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

file(GLOB PATHWARP_TOOLS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
list(FILTER PATHWARP_TOOLS_SOURCES EXCLUDE REGEX ".*/(main|cmd_[a-z_]+)\\.cc$")
add_library(pathwarp_tools ${PATHWARP_TOOLS_SOURCES})
add_library(pathwarp::tools ALIAS pathwarp_tools)
set_target_properties(pathwarp_tools PROPERTIES EXPORT_NAME tools OUTPUT_NAME pathwarp_tools)
target_include_directories(pathwarp_tools PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pathwarp_tools PUBLIC pathwarp::planner pathwarp_output
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json PkgConfig::CAIRO)
if(PATHWARP_BUILD_SIM)
  target_link_libraries(pathwarp_tools PUBLIC pathwarp::sim)
  target_compile_definitions(pathwarp_tools PUBLIC PATHWARP_HAVE_SIM=1)
endif()
pathwarp_warnings(pathwarp_tools)
# install: the static library, its headers and its own export set (the
# package config finds yaml-cpp, nlohmann_json and cairo for it)
install(TARGETS pathwarp_tools EXPORT pathwarpToolsTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT pathwarpToolsTargets NAMESPACE pathwarp::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pathwarp)

# the command-line tool: main.cc dispatches to cmd_*.cc
file(GLOB PATHWARP_CLI_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cc ${CMAKE_CURRENT_SOURCE_DIR}/src/cmd_*.cc)
if(PATHWARP_CLI_SOURCES)
  add_executable(pathwarp-full ${PATHWARP_CLI_SOURCES})
  target_link_libraries(pathwarp-full PRIVATE pathwarp::tools CLI11::CLI11 nlohmann_json::nlohmann_json)
  pathwarp_warnings(pathwarp-full)
  install(TARGETS pathwarp-full RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# the light front end `pathwarp` (front_end/main.cc): plan and --help without
# the sim library's MuJoCo, OSMesa, FFmpeg and assimp; the rest in pathwarp-full.
# Its tools library is the same sources compiled without PATHWARP_HAVE_SIM.
if(PATHWARP_BUILD_SIM)
  add_library(pathwarp_tools_light STATIC ${PATHWARP_TOOLS_SOURCES})
  target_include_directories(pathwarp_tools_light PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(pathwarp_tools_light PUBLIC pathwarp::planner pathwarp_output
    PRIVATE yaml-cpp nlohmann_json::nlohmann_json PkgConfig::CAIRO)
  pathwarp_warnings(pathwarp_tools_light)
  set(PATHWARP_FRONT_END_TOOLS pathwarp_tools_light)
else()
  set(PATHWARP_FRONT_END_TOOLS pathwarp_tools)
endif()
set(PATHWARP_FULL_HELP ${CMAKE_CURRENT_BINARY_DIR}/front_end/full_help.inc)
add_custom_command(OUTPUT ${PATHWARP_FULL_HELP}
  COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
          ${CMAKE_COMMAND} -DFULL=$<TARGET_FILE:pathwarp-full> -DOUT=${PATHWARP_FULL_HELP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/front_end/gen_help.cmake
  DEPENDS pathwarp-full ${CMAKE_CURRENT_SOURCE_DIR}/front_end/gen_help.cmake
  COMMENT "pathwarp-full --help for the front end")
add_executable(pathwarp ${CMAKE_CURRENT_SOURCE_DIR}/front_end/main.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/cmd_plan.cc ${PATHWARP_FULL_HELP})
target_include_directories(pathwarp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
  ${CMAKE_CURRENT_BINARY_DIR}/front_end)
target_link_libraries(pathwarp PRIVATE ${PATHWARP_FRONT_END_TOOLS} CLI11::CLI11)
# cmd_plan.cc without the figures (--figures runs in pathwarp-full), and only
# the shared libraries its objects use (cairo comes with the tools library's
# link interface; GCC on Debian links --as-needed by default, clang does not),
# so that the front end does not load cairo
target_compile_definitions(pathwarp PRIVATE PATHWARP_FRONT_END=1)
target_link_options(pathwarp PRIVATE LINKER:--as-needed)
pathwarp_warnings(pathwarp)
install(TARGETS pathwarp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
