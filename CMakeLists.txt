cmake_minimum_required(VERSION 3.22)
project(pdeode VERSION 0.1.0 LANGUAGES CXX C
        DESCRIPTION "PDE-ODE cascades: plugins, Sylvester and backstepping designs, simulation")

if(POLICY CMP0167)
  cmake_policy(SET CMP0167 NEW)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PDEODE_BUILD_TESTS "Build the test suite" ON)
option(PDEODE_BUILD_BENCHMARKS "Build the benchmarks under tools/bench" ON)
option(PDEODE_BUILD_PYTHON "Build the Python module pdeode (pybind11)" ON)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

# Every dependency comes from a Debian 12 package (tools/setup.sh installs them).
find_package(Boost 1.74 REQUIRED CONFIG)               # Boost::headers (Boost.DLL is header-only)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)                         # target `yaml-cpp` in 0.7
find_package(CLI11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX HL)         # FindHDF5: Debian ships no CMake config; HL: dimension scales
find_package(ZLIB REQUIRED)                             # run files' chunks compressed off the integrator's thread
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)                # every --json output
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode arkode nvecserial sunmatrixsparse sunlinsolklu
             sunlinsolspgmr sunnonlinsolfixedpoint)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)

# One layout for the build tree and an installed prefix, so the host finds its plugins and
# scripts by one relative rule in both (framework/src/plugin/registry.cpp,
# tools/pdeode/plot_script.cpp): libpdeode in <root>/<libdir>, the built-in plugins in
# <root>/<libdir>/pdeode/plugins, the host in <root>/<bindir>, the plot scripts in
# <root>/<datadir>/pdeode. An installed prefix can then be moved as a whole.
foreach(kind LIBDIR BINDIR DATADIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${kind}}")
    message(FATAL_ERROR "CMAKE_INSTALL_${kind}=${CMAKE_INSTALL_${kind}}: pdeode installs "
                        "relocatably and needs folders relative to the prefix")
  endif()
endforeach()
set(PDEODE_PLUGIN_SUBDIR pdeode/plugins)  # relative to the folder of libpdeode
set(PDEODE_LIBRARY_BUILD_DIR ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(PDEODE_PLUGIN_BUILD_DIR ${PDEODE_LIBRARY_BUILD_DIR}/${PDEODE_PLUGIN_SUBDIR})
set(PDEODE_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/${PDEODE_PLUGIN_SUBDIR})  # under the prefix
set(PDEODE_RUNTIME_BUILD_DIR ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
set(PDEODE_DATA_BUILD_DIR ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/pdeode)
set(PDEODE_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/pdeode)

# PDEODE_DEMAND records __FILE__: make it relative to the source tree, so no path of the machine
# that built pdeode ends up in what is installed.
add_compile_options($<$<CXX_COMPILER_ID:GNU,Clang>:-fmacro-prefix-map=${PROJECT_SOURCE_DIR}/=>)

include(PdeodeWarnings)
add_subdirectory(framework)
include(PdeodePlugin)
add_subdirectory(plugins)
add_subdirectory(tools)
set(PDEODE_PYTHON_MODULE OFF)
if(PDEODE_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(PDEODE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(PdeodePackage)
