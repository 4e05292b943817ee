find_package(GTest REQUIRED)
include(GoogleTest)

# pdeode_add_test(NAME <name> SOURCES <file>... [LIBS <lib>...] [COST <c>])
# COST: ctest starts tests of higher cost first; a test that takes minutes then runs beside the
# others instead of alone at the end of `ctest -j` (a fresh build has no timings to go by).
function(pdeode_add_test)
  cmake_parse_arguments(ARG "" "NAME;COST" "SOURCES;LIBS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  # One translation unit per test executable: each test file parses GoogleTest, Eigen and the
  # framework headers once instead of once per file (the ASan build's largest cost).
  set_target_properties(${ARG_NAME} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  target_link_libraries(${ARG_NAME} PRIVATE pdeode_framework pdeode_warnings GTest::gtest
                        GTest::gmock GTest::gtest_main ${ARG_LIBS})
  target_include_directories(${ARG_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${ARG_NAME} PRIVATE
    PDEODE_TEST_PLUGIN_DIR="${PDEODE_PLUGIN_BUILD_DIR}"
    PDEODE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    PDEODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(ARG_COST)
    gtest_discover_tests(${ARG_NAME} TEST_PREFIX "${ARG_NAME}." DISCOVERY_TIMEOUT 60 PROPERTIES COST ${ARG_COST})
  else()
    gtest_discover_tests(${ARG_NAME} TEST_PREFIX "${ARG_NAME}." DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(plugin_abi)
add_subdirectory(scenario)
add_subdirectory(plugins)
add_subdirectory(numerics)
add_subdirectory(synthesis)
add_subdirectory(conformance)
add_subdirectory(simulation)
add_subdirectory(backstepping)
add_subdirectory(compare)
add_subdirectory(batch)
add_subdirectory(verification)
add_subdirectory(regulation)
add_subdirectory(fuzz)
add_subdirectory(figures)
if(PDEODE_PYTHON_MODULE)
  add_subdirectory(python)
endif()

# Every citation of the paper uses the paper's own numbering (tests/docs/paper_numbering_check.py).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs.paper_numbering
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/docs/paper_numbering_check.py ${PROJECT_SOURCE_DIR})
endif()
