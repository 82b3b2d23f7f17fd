# pathwarp::planner: pure numerics (Eigen only; no MuJoCo, no file I/O).
file(GLOB PATHWARP_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(pathwarp_planner ${PATHWARP_PLANNER_SOURCES})
add_library(pathwarp::planner ALIAS pathwarp_planner)
set_target_properties(pathwarp_planner PROPERTIES EXPORT_NAME planner OUTPUT_NAME pathwarp_planner)
target_include_directories(pathwarp_planner PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pathwarp_planner PUBLIC Eigen3::Eigen)
pathwarp_warnings(pathwarp_planner)
install(TARGETS pathwarp_planner EXPORT pathwarpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
