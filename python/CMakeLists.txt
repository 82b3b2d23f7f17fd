# The Python module `pathwarp` (pybind11): a package in build/python/pathwarp
# (import with PYTHONPATH=build/python), installed into PATHWARP_PYTHON_INSTALL_DIR.
# Debian's interpreter by default (pybind11-dev and python3-numpy are built for
# it); another one with -DPython3_EXECUTABLE=...
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the module")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

set(PATHWARP_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/pathwarp)
pybind11_add_module(pathwarp_python MODULE src/module.cc)
set_target_properties(pathwarp_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${PATHWARP_PYTHON_DIR})
target_link_libraries(pathwarp_python PRIVATE pathwarp::tools nlohmann_json::nlohmann_json)
target_compile_options(pathwarp_python PRIVATE -Wall -Wextra)

# what the module was built for, for a clear message (and numpy's folder) when
# another interpreter imports it (e.g. a pyenv python3 without numpy)
execute_process(COMMAND ${Python3_EXECUTABLE} -c
  "import numpy, os; print(os.path.dirname(os.path.dirname(numpy.__file__)), end='')"
  OUTPUT_VARIABLE PATHWARP_NUMPY_DIR RESULT_VARIABLE numpy_missing ERROR_QUIET)
if(numpy_missing)
  message(FATAL_ERROR "the Python module needs numpy for ${Python3_EXECUTABLE} "
    "(Debian: python3-numpy; tools/setup.sh installs it)")
endif()
configure_file(pathwarp/_build.py.in ${PATHWARP_PYTHON_DIR}/_build.py @ONLY)

# the pure-Python part, copied beside the extension
set(PATHWARP_PYTHON_SOURCES pathwarp/__init__.py)
foreach(f ${PATHWARP_PYTHON_SOURCES})
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${PROJECT_BINARY_DIR}/python/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND PATHWARP_PYTHON_COPIED ${PROJECT_BINARY_DIR}/python/${f})
endforeach()
add_custom_target(pathwarp_python_files ALL DEPENDS ${PATHWARP_PYTHON_COPIED})
add_dependencies(pathwarp_python pathwarp_python_files)

set(PATHWARP_PYTHON_INSTALL_DIR
  "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
  CACHE STRING "Where `cmake --install` puts the Python package (relative: to the prefix)")
install(TARGETS pathwarp_python LIBRARY DESTINATION ${PATHWARP_PYTHON_INSTALL_DIR}/pathwarp)
install(FILES ${PATHWARP_PYTHON_SOURCES} ${PATHWARP_PYTHON_DIR}/_build.py
  DESTINATION ${PATHWARP_PYTHON_INSTALL_DIR}/pathwarp)

# its tests (pytest, CTest label python): tests/CMakeLists.txt
