# pathwarp::sim: MuJoCo model generation, replay, metrics and rendering.
find_package(mujoco REQUIRED)
# off-screen rendering (OSMesa), video (FFmpeg libraries) and stills (libpng)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
find_package(PNG REQUIRED)
# mesh files (environment and visual bodies)
find_package(assimp REQUIRED)

file(GLOB PATHWARP_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
if(PATHWARP_SIM_SOURCES)
  add_library(pathwarp_sim ${PATHWARP_SIM_SOURCES})
else()
  add_library(pathwarp_sim INTERFACE)
endif()
add_library(pathwarp::sim ALIAS pathwarp_sim)
set_target_properties(pathwarp_sim PROPERTIES EXPORT_NAME sim)
if(PATHWARP_SIM_SOURCES)
  target_include_directories(pathwarp_sim PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(pathwarp_sim PUBLIC pathwarp::planner mujoco::mujoco
    pathwarp_output
    PRIVATE PkgConfig::OSMESA PkgConfig::FFMPEG PNG::PNG assimp::assimp)
  pathwarp_warnings(pathwarp_sim)
endif()

# install: the static library, its headers and its own export set (the
# package config finds MuJoCo, OSMesa, FFmpeg, libpng and assimp for it)
if(PATHWARP_SIM_SOURCES)
  install(TARGETS pathwarp_sim EXPORT pathwarpSimTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT pathwarpSimTargets NAMESPACE pathwarp::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pathwarp)
endif()
