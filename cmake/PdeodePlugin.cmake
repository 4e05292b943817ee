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
