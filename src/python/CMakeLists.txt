# python: the `covsim` package (pybind11) over the app layer. In the build tree it is
# <build>/python/covsim/ (__init__.py and the compiled _covsim module):
#   PYTHONPATH=<build>/python python3 -c "import covsim"
# COVSIM_PYTHON: AUTO (the default) builds it when pybind11 and NumPy are found, ON requires
# them, OFF skips it. A sanitized build skips it under AUTO: a plain python3 cannot load an
# ASan-instrumented module without preloading the runtime.
set(COVSIM_PYTHON AUTO CACHE STRING "Build the covsim Python module: AUTO, ON or OFF")
set_property(CACHE COVSIM_PYTHON PROPERTY STRINGS AUTO ON OFF)
if(COVSIM_PYTHON STREQUAL "OFF" OR
   (COVSIM_PYTHON STREQUAL "AUTO" AND (COVSIM_SANITIZE OR COVSIM_FUZZ)))
  return()
endif()

# Debian's interpreter is the one with python3-numpy; another python3 first on PATH (pyenv)
# may lack it. -DPython3_EXECUTABLE=... picks another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
set(python_quiet QUIET)
if(COVSIM_PYTHON STREQUAL "ON")
  set(python_quiet "")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy ${python_quiet})
if(Python3_FOUND)
  find_package(pybind11 CONFIG ${python_quiet})
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  if(COVSIM_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "COVSIM_PYTHON=ON needs Python 3 with its development files and NumPy, "
      "and pybind11 (Debian: python3-dev python3-numpy pybind11-dev; scripts/setup.sh installs "
      "them); found: Python3 ${Python3_FOUND} (${Python3_EXECUTABLE}), pybind11 "
      "${pybind11_FOUND}. -DCOVSIM_PYTHON=OFF builds without the module.")
  endif()
  message(STATUS "covsim: the Python module is not built (needs python3-dev, python3-numpy, "
    "pybind11-dev)")
  return()
endif()

set(COVSIM_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "The build tree's Python path")
set(COVSIM_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "The module's interpreter")

# NO_EXTRAS: no link-time optimisation of the module against static libraries built without it.
pybind11_add_module(covsim_python MODULE NO_EXTRAS
  module.cpp
  scene_binding.cpp
  simulation_binding.cpp
  python_controller.cpp
  arrays.cpp)
target_link_libraries(covsim_python PRIVATE covsim_app covsim_warnings)
# covsim.__version__ (module.cpp); pip's setup.py reads the same project(VERSION).
set_source_files_properties(module.cpp PROPERTIES COMPILE_DEFINITIONS
  "COVSIM_VERSION=\"${PROJECT_VERSION}\"")
set_target_properties(covsim_python PROPERTIES OUTPUT_NAME _covsim
  LIBRARY_OUTPUT_DIRECTORY ${COVSIM_PYTHON_DIR}/covsim)
# The package's Python half (its modules, their type stubs and the py.typed marker) beside the
# compiled module, each copied again whenever it changes; a module added is found at the next
# build.
file(GLOB COVSIM_PYTHON_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/covsim
  covsim/*.py covsim/*.pyi covsim/py.typed)
set(python_copies "")
foreach(file ${COVSIM_PYTHON_FILES})
  add_custom_command(OUTPUT ${COVSIM_PYTHON_DIR}/covsim/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/covsim/${file}
      ${COVSIM_PYTHON_DIR}/covsim/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/covsim/${file})
  list(APPEND python_copies ${COVSIM_PYTHON_DIR}/covsim/${file})
endforeach()
add_custom_target(covsim_python_package ALL DEPENDS ${python_copies})
add_dependencies(covsim_python covsim_python_package)

# Installed where the interpreter looks: its site folder relative to its prefix (Debian:
# lib/python3/dist-packages), under CMAKE_INSTALL_PREFIX. The package finds the assets in
# <prefix>/share/covsim/assets from its own location (covsim/__init__.py).
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print(sys.prefix)"
  OUTPUT_VARIABLE python_prefix OUTPUT_STRIP_TRAILING_WHITESPACE)
file(RELATIVE_PATH python_site "${python_prefix}" "${Python3_SITEARCH}")
if(python_site MATCHES "^\\.\\." OR IS_ABSOLUTE "${python_site}")
  set(python_site ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
endif()
set(COVSIM_PYTHON_INSTALL_DIR ${python_site} CACHE STRING
  "Where cmake --install puts the covsim package, relative to the prefix")
install(TARGETS covsim_python LIBRARY DESTINATION ${COVSIM_PYTHON_INSTALL_DIR}/covsim)
list(TRANSFORM COVSIM_PYTHON_FILES PREPEND covsim/ OUTPUT_VARIABLE python_sources)
install(FILES ${python_sources} DESTINATION ${COVSIM_PYTHON_INSTALL_DIR}/covsim)
