# An out-of-tree pdeode plugin: the complete build of a plugin that lives outside pdeode's tree.
#
#   cmake -S . -B build -Dpdeode_DIR=<pdeode build dir or <prefix>/lib/cmake/pdeode>
#   cmake --build build
#   pdeode --plugin-path build/example_lag.so plugin-check example_lag
#
# With -DEXAMPLE_LAG_BUILD_TESTS=ON it also builds the GoogleTest conformance suite for the
# plugin (needs GoogleTest, libgtest-dev): `ctest --test-dir build`.
#
# pdeode's own test suite builds it this way against the build tree and, with the tests, against
# an installed prefix (tests/conformance).
cmake_minimum_required(VERSION 3.22)
project(pdeode_example_plugin VERSION 1.0.0 LANGUAGES CXX)

# The host refuses a plugin whose build fingerprint differs from its own (compiler version,
# __cplusplus, libstdc++ ABI, Eigen version): build with the compiler and standard pdeode used.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(pdeode REQUIRED)

# example_lag.so in this project's binary dir (OUTPUT_DIRECTORY <dir> puts it elsewhere).
pdeode_add_plugin(NAME example_lag SOURCES example_lag.cpp)

# Off by default: the plugin itself needs nothing but pdeode.
option(EXAMPLE_LAG_BUILD_TESTS "Build the conformance tests of example_lag" OFF)
if(EXAMPLE_LAG_BUILD_TESTS)
  enable_testing()
  pdeode_add_conformance_test(NAME example_lag_conformance
                              SOURCES example_lag_conformance_test.cpp
                              PLUGINS example_lag)
endif()
