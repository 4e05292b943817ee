# The `pdeode` command line host. It links the framework only: plugins are discovered at run time.
add_executable(pdeode_cli
  pdeode/main.cpp
  pdeode/command_plugins.cpp
  pdeode/command_plugin_check.cpp
  pdeode/command_design.cpp
  pdeode/command_run.cpp
  pdeode/command_compare.cpp
  pdeode/plot_script.cpp
)
set_target_properties(pdeode_cli PROPERTIES OUTPUT_NAME pdeode
                      INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}"
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(pdeode_cli PRIVATE pdeode_framework CLI11::CLI11 pdeode_warnings)
# `pdeode compare` draws with this script; PDEODE_PLOT_COMPARE_SCRIPT in the environment overrides it.
target_compile_definitions(pdeode_cli PRIVATE
  PDEODE_PLOT_COMPARE_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot_compare.py")
install(TARGETS pdeode_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(PDEODE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
