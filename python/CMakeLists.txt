# The Python module `pdeode` (docs/python.md): the pure-Python package python/pdeode plus the
# native extension pdeode._pdeode (pybind11), linked to libpdeode like the host, so it finds the
# built-in plugins by the same rule (next to libpdeode).
#
# In the build tree the package is ${PROJECT_BINARY_DIR}/python/pdeode:
#   PYTHONPATH=build/release/python python3 -c "import pdeode"
# Installed, it goes to <prefix>/lib/python3.X/dist-packages/pdeode (on sys.path for /usr/local).

# Debian's interpreter, the one its python3-numpy/scipy/h5py/xarray packages belong to (a pyenv or
# venv python first on PATH would not have them); -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG)
if(NOT Python3_Development.Module_FOUND OR NOT pybind11_FOUND)
  message(STATUS "pybind11 or the Python headers not found: no Python module (install pybind11-dev python3-dev)")
  set(PDEODE_PYTHON_MODULE OFF PARENT_SCOPE)
  return()
endif()
set(PDEODE_PYTHON_MODULE ON PARENT_SCOPE)
set(PDEODE_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)  # the tests' interpreter

set(pdeode_python_build_dir ${PROJECT_BINARY_DIR}/python/pdeode)
set(pdeode_python_install_dir
    ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages/pdeode)
set(PDEODE_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python PARENT_SCOPE)
# The folder that goes on PYTHONPATH once installed (relative to the prefix; the install test).
get_filename_component(pdeode_python_package_install_dir ${pdeode_python_install_dir} DIRECTORY)
set(PDEODE_PYTHON_PACKAGE_INSTALL_DIR ${pdeode_python_package_install_dir} PARENT_SCOPE)

pybind11_add_module(pdeode_python MODULE
  src/module.cpp
  src/bind_errors.cpp
  src/bind_scenario.cpp
  src/bind_design.cpp
  src/bind_run.cpp
  src/bind_model.cpp)
target_link_libraries(pdeode_python PRIVATE pdeode_framework pdeode_warnings)
file(RELATIVE_PATH pdeode_lib_from_python_build ${pdeode_python_build_dir} ${PDEODE_LIBRARY_BUILD_DIR})
set(pdeode_wheel_lib_dir _libs)  # libpdeode's folder inside the package, in a wheel (below)
file(RELATIVE_PATH pdeode_lib_from_python_install
     ${CMAKE_INSTALL_PREFIX}/${pdeode_python_install_dir} ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(pdeode_python PROPERTIES
  OUTPUT_NAME _pdeode
  LIBRARY_OUTPUT_DIRECTORY ${pdeode_python_build_dir}
  BUILD_RPATH "$ORIGIN/${pdeode_lib_from_python_build}"
  # The wheel's folder first (it exists only in a wheel, below), then the prefix's libdir.
  INSTALL_RPATH "$ORIGIN/${pdeode_wheel_lib_dir};$ORIGIN/${pdeode_lib_from_python_install}")

# The pure-Python files, copied at build time (an edited file is picked up by the next build).
set(pdeode_python_sources __init__.py _runfile.py _convert.py _batch.py figures.py)
set(pdeode_python_copies)
foreach(source ${pdeode_python_sources})
  add_custom_command(OUTPUT ${pdeode_python_build_dir}/${source}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/pdeode/${source} ${pdeode_python_build_dir}/${source}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pdeode/${source}
    COMMENT "Copying pdeode/${source} to the build's Python package")
  list(APPEND pdeode_python_copies ${pdeode_python_build_dir}/${source})
endforeach()
add_custom_target(pdeode_python_sources ALL DEPENDS ${pdeode_python_copies})
add_dependencies(pdeode_python pdeode_python_sources)

install(TARGETS pdeode_python LIBRARY DESTINATION ${pdeode_python_install_dir})
list(TRANSFORM pdeode_python_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/pdeode/)
install(FILES ${pdeode_python_sources} DESTINATION ${pdeode_python_install_dir})

# A wheel (pyproject.toml, python/build_backend/pdeode_build.py) is one folder, pdeode/, holding
# the package, libpdeode in pdeode/_libs and the built-in plugins beside it by the one rule
# (_libs/pdeode/plugins). Its own component, left out of a plain install, so the same build tree
# installs both ways with no reconfiguration:
#   cmake --build <build> --target pdeode_python_wheel
#   cmake --install <build> --component python_wheel --prefix <staging>
# NAMELINK_SKIP: a wheel holds no symbolic links; the backend stores the soname link as a file.
get_property(pdeode_built_in_plugins GLOBAL PROPERTY PDEODE_BUILT_IN_PLUGINS)
install(TARGETS pdeode_python LIBRARY DESTINATION pdeode COMPONENT python_wheel EXCLUDE_FROM_ALL)
install(FILES ${pdeode_python_sources} DESTINATION pdeode COMPONENT python_wheel EXCLUDE_FROM_ALL)
install(TARGETS pdeode_framework LIBRARY DESTINATION pdeode/${pdeode_wheel_lib_dir} NAMELINK_SKIP
        COMPONENT python_wheel EXCLUDE_FROM_ALL)
install(TARGETS ${pdeode_built_in_plugins}
        LIBRARY DESTINATION pdeode/${pdeode_wheel_lib_dir}/${PDEODE_PLUGIN_SUBDIR}
        COMPONENT python_wheel EXCLUDE_FROM_ALL)
add_custom_target(pdeode_python_wheel)
add_dependencies(pdeode_python_wheel pdeode_python ${pdeode_built_in_plugins})
