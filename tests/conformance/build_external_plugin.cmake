# cmake -P script run by the test conformance.external_plugin.build: configures and builds the
# out-of-tree plugin in tests/external_plugin against this build tree's exported package
# (pdeode_DIR = the build dir, which holds pdeodeConfig.cmake and pdeodeTargets.cmake), with the
# same compiler, build type and flags as this build (sanitizer flags included, so an ASan host
# loads an ASan plugin). Fails with the full output of the step that failed.
#
# Variables: SOURCE_DIR BINARY_DIR PDEODE_DIR GENERATOR BUILD_TYPE CXX_COMPILER CXX_FLAGS
#            EXE_LINKER_FLAGS SHARED_LINKER_FLAGS MODULE_LINKER_FLAGS PLUGIN_FILE, and optional
#            CONFIGURE_ARGS (more -D options for the plugin project, e.g. to build its tests).
foreach(required SOURCE_DIR BINARY_DIR PDEODE_DIR PLUGIN_FILE)
  if(NOT DEFINED ${required} OR "${${required}}" STREQUAL "")
    message(FATAL_ERROR "build_external_plugin.cmake: -D${required}=... is required")
  endif()
endforeach()

set(configure_args -S ${SOURCE_DIR} -B ${BINARY_DIR} -Dpdeode_DIR=${PDEODE_DIR})
if(GENERATOR)
  list(APPEND configure_args -G ${GENERATOR})
endif()
if(BUILD_TYPE)
  list(APPEND configure_args -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
endif()
if(CXX_COMPILER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
# Always passed (possibly empty), so a reused build dir never keeps stale flags.
list(APPEND configure_args
  "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
  "-DCMAKE_EXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}"
  "-DCMAKE_SHARED_LINKER_FLAGS=${SHARED_LINKER_FLAGS}"
  "-DCMAKE_MODULE_LINKER_FLAGS=${MODULE_LINKER_FLAGS}"
  ${CONFIGURE_ARGS})

# A generator change cannot reuse the old cache.
if(EXISTS ${BINARY_DIR}/CMakeCache.txt AND GENERATOR)
  file(STRINGS ${BINARY_DIR}/CMakeCache.txt cached REGEX "^CMAKE_GENERATOR:INTERNAL=")
  if(NOT cached STREQUAL "CMAKE_GENERATOR:INTERNAL=${GENERATOR}")
    file(REMOVE_RECURSE ${BINARY_DIR})
  endif()
endif()

function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT result EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "external plugin: ${what} failed (${result})\n$ ${command}\n${out}")
  endif()
  message(STATUS "external plugin: ${what} ok")
endfunction()

run_step("configure" ${CMAKE_COMMAND} ${configure_args})
run_step("build" ${CMAKE_COMMAND} --build ${BINARY_DIR})
if(NOT EXISTS ${PLUGIN_FILE})
  message(FATAL_ERROR "external plugin: the build succeeded but ${PLUGIN_FILE} is missing")
endif()
message(STATUS "external plugin: built ${PLUGIN_FILE}")
