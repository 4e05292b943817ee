# The `pdeode` command line host. It links the framework only: plugins are discovered at run time.
add_executable(pdeode_cli
  pdeode/main.cpp
  pdeode/command_plugins.cpp
  pdeode/command_plugin_check.cpp
  pdeode/command_design.cpp
  pdeode/command_run.cpp
  pdeode/command_compare.cpp
  pdeode/plot_script.cpp
  pdeode/command_batch.cpp
  pdeode/command_report.cpp
  pdeode/batch_local.cpp
  pdeode/batch_mpi.cpp
  pdeode/batch_progress.cpp
  pdeode/json_summary.cpp
)
# Relative paths from the host's folder to the library and data folders: the same in the build
# tree and in any prefix (top-level CMakeLists.txt), so nothing absolute is compiled in.
file(RELATIVE_PATH pdeode_lib_from_bin ${PDEODE_RUNTIME_BUILD_DIR} ${PDEODE_LIBRARY_BUILD_DIR})
file(RELATIVE_PATH pdeode_data_from_bin ${PDEODE_RUNTIME_BUILD_DIR} ${PDEODE_DATA_BUILD_DIR})
set_target_properties(pdeode_cli PROPERTIES OUTPUT_NAME pdeode
                      INSTALL_RPATH "$ORIGIN/${pdeode_lib_from_bin}"
                      RUNTIME_OUTPUT_DIRECTORY ${PDEODE_RUNTIME_BUILD_DIR})
target_link_libraries(pdeode_cli PRIVATE pdeode_framework CLI11::CLI11 nlohmann_json::nlohmann_json pdeode_warnings)
# `mpirun -n P pdeode batch` (tools/pdeode/batch_mpi.h); without MPI the rest still builds.
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  target_link_libraries(pdeode_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(pdeode_cli PRIVATE PDEODE_WITH_MPI=1)
else()
  message(STATUS "MPI not found: pdeode batch runs on one machine only (install libopenmpi-dev)")
  target_compile_definitions(pdeode_cli PRIVATE PDEODE_WITH_MPI=0)
endif()
# `pdeode report` and `pdeode compare` draw with plot_report.py and plot_compare.py, found in
# <host folder>/${pdeode_data_from_bin} (tools/pdeode/plot_script.cpp); PDEODE_PLOT_REPORT_SCRIPT
# and PDEODE_PLOT_COMPARE_SCRIPT in the environment override them. plot.py draws a run file by
# hand. The build copies them (at build time, so an edited script is picked up) to where an
# install puts them, so the build tree's host finds them by the same rule.
target_compile_definitions(pdeode_cli PRIVATE PDEODE_DATA_FROM_BINDIR="${pdeode_data_from_bin}")
set(pdeode_scripts plot_report.py plot_compare.py plot.py)
set(pdeode_script_copies)
foreach(script ${pdeode_scripts})
  add_custom_command(OUTPUT ${PDEODE_DATA_BUILD_DIR}/${script}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${script}
            ${PDEODE_DATA_BUILD_DIR}/${script}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${script}
    COMMENT "Copying ${script} to the build's data folder")
  list(APPEND pdeode_script_copies ${PDEODE_DATA_BUILD_DIR}/${script})
endforeach()
# The scripts draw with pdeode's figure library, python/pdeode/figures.py (also pdeode.plot):
# beside them as pdeode_figures.py, loaded by its file, so they need no pdeode package.
set(pdeode_figures_library ${PROJECT_SOURCE_DIR}/python/pdeode/figures.py)
add_custom_command(OUTPUT ${PDEODE_DATA_BUILD_DIR}/pdeode_figures.py
  COMMAND ${CMAKE_COMMAND} -E copy ${pdeode_figures_library} ${PDEODE_DATA_BUILD_DIR}/pdeode_figures.py
  DEPENDS ${pdeode_figures_library}
  COMMENT "Copying python/pdeode/figures.py to the build's data folder as pdeode_figures.py")
list(APPEND pdeode_script_copies ${PDEODE_DATA_BUILD_DIR}/pdeode_figures.py)
add_custom_target(pdeode_scripts ALL DEPENDS ${pdeode_script_copies})
add_dependencies(pdeode_cli pdeode_scripts)

install(TARGETS pdeode_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
list(TRANSFORM pdeode_scripts PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
install(PROGRAMS ${pdeode_scripts} DESTINATION ${PDEODE_DATA_INSTALL_DIR})
install(FILES ${pdeode_figures_library} DESTINATION ${PDEODE_DATA_INSTALL_DIR} RENAME pdeode_figures.py)

if(PDEODE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
