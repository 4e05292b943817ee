# pdeode_add_plugin(NAME <name> SOURCES <file>...)
#
# Builds a PDE plugin as a MODULE library named <name>.so in the plugin folder the host searches.
# Hidden visibility: only the Boost.DLL aliases (descriptor and factory) are exported, so one
# plugin's symbols can never shadow another's. Works in this tree and, through
# find_package(pdeode), out of tree (then the library lands in the caller's binary dir).
function(pdeode_add_plugin)
  cmake_parse_arguments(ARG "" "NAME;OUTPUT_DIRECTORY" "SOURCES" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SOURCES)
    message(FATAL_ERROR "pdeode_add_plugin: NAME and SOURCES are required")
  endif()
  if(NOT ARG_OUTPUT_DIRECTORY)
    if(DEFINED PDEODE_PLUGIN_BUILD_DIR)
      set(ARG_OUTPUT_DIRECTORY ${PDEODE_PLUGIN_BUILD_DIR})
    else()
      set(ARG_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    endif()
  endif()
  add_library(${ARG_NAME} MODULE ${ARG_SOURCES})
  # The host checks __cplusplus in the build fingerprint: build plugins as C++17 like the host.
  set_target_properties(${ARG_NAME} PROPERTIES
    CXX_STANDARD 17
    CXX_STANDARD_REQUIRED ON
    CXX_EXTENSIONS OFF
    PREFIX ""
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN YES
    LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  target_compile_definitions(${ARG_NAME} PRIVATE PDEODE_PLUGIN_NAME="${ARG_NAME}")
  # Built-in plugins (no explicit folder) are installed where the installed host looks:
  # PDEODE_PLUGIN_INSTALL_DIR is relative, <prefix>/<libdir>/pdeode/plugins, next to libpdeode.
  if(DEFINED PDEODE_PLUGIN_INSTALL_DIR AND NOT ARG_OUTPUT_DIRECTORY STREQUAL "" AND
     ARG_OUTPUT_DIRECTORY STREQUAL PDEODE_PLUGIN_BUILD_DIR)
    install(TARGETS ${ARG_NAME} LIBRARY DESTINATION ${PDEODE_PLUGIN_INSTALL_DIR})
    set_property(GLOBAL APPEND PROPERTY PDEODE_BUILT_IN_PLUGINS ${ARG_NAME})  # for the wheel (python/)
  endif()
  if(TARGET pdeode::framework)
    target_link_libraries(${ARG_NAME} PRIVATE pdeode::framework)
  else()
    target_link_libraries(${ARG_NAME} PRIVATE pdeode_framework)
  endif()
  if(TARGET pdeode_warnings)
    target_link_libraries(${ARG_NAME} PRIVATE pdeode_warnings)
  endif()
endfunction()

# pdeode_add_conformance_test(NAME <test> SOURCES <file.cpp>... PLUGINS <plugin target>...
#                             [LIBS <lib>...])
#
# The GoogleTest conformance suite (pdeode/testing/conformance_suite.h, installed with the
# headers) for plugins built with pdeode_add_plugin: an executable <test> from SOURCES, whose
# PDEODE_PLUGIN_CONFORMANCE(Name, "plugin", {{"key", "value"}, ...}) lines load the plugins from
# the folder they are built into (PDEODE_TEST_PLUGIN_DIR), one CTest test per line
# (<test>.PluginConformance.<Name>). Call enable_testing() first. The plugins are built before
# the test; all of them must land in one folder (PDEODE_PLUGIN_CONFORMANCE_AT takes any other).
function(pdeode_add_conformance_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;PLUGINS;LIBS" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SOURCES OR NOT ARG_PLUGINS)
    message(FATAL_ERROR "pdeode_add_conformance_test: NAME, SOURCES and PLUGINS are required")
  endif()
  set(plugin_dir "")
  foreach(plugin ${ARG_PLUGINS})
    if(NOT TARGET ${plugin})
      message(FATAL_ERROR "pdeode_add_conformance_test(${ARG_NAME}): '${plugin}' is no target; "
                          "call pdeode_add_plugin(NAME ${plugin} ...) first")
    endif()
    get_target_property(dir ${plugin} LIBRARY_OUTPUT_DIRECTORY)
    if(plugin_dir STREQUAL "")
      set(plugin_dir ${dir})
      set(first ${plugin})
    elseif(NOT dir STREQUAL plugin_dir)
      message(FATAL_ERROR "pdeode_add_conformance_test(${ARG_NAME}): '${plugin}' lands in "
                          "${dir}, '${first}' in ${plugin_dir}; the suite loads one folder")
    endif()
  endforeach()

  # Found here so a plugin project that builds no tests does not need GoogleTest at all.
  if(NOT TARGET GTest::gtest_main)
    find_package(GTest REQUIRED)
  endif()
  include(GoogleTest)

  add_executable(${ARG_NAME} ${ARG_SOURCES})
  # The suite is compiled against the plugin ABI headers: same standard as host and plugins.
  set_target_properties(${ARG_NAME} PROPERTIES
    CXX_STANDARD 17
    CXX_STANDARD_REQUIRED ON
    CXX_EXTENSIONS OFF)
  if(TARGET pdeode::framework)
    target_link_libraries(${ARG_NAME} PRIVATE pdeode::framework)
  else()
    target_link_libraries(${ARG_NAME} PRIVATE pdeode_framework)
  endif()
  if(TARGET pdeode_warnings)
    target_link_libraries(${ARG_NAME} PRIVATE pdeode_warnings)
  endif()
  target_link_libraries(${ARG_NAME} PRIVATE GTest::gtest GTest::gtest_main ${ARG_LIBS})
  # The folder from the first plugin's actual file, whatever its output directory setting.
  target_compile_definitions(${ARG_NAME} PRIVATE
    PDEODE_TEST_PLUGIN_DIR="$<TARGET_FILE_DIR:${first}>")
  add_dependencies(${ARG_NAME} ${ARG_PLUGINS})
  gtest_discover_tests(${ARG_NAME} TEST_PREFIX "${ARG_NAME}." DISCOVERY_TIMEOUT 60)
endfunction()
