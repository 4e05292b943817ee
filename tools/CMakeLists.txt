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
)
set_target_properties(pdeode_cli PROPERTIES OUTPUT_NAME pdeode
                      INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}"
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(pdeode_cli PRIVATE pdeode_framework CLI11::CLI11 pdeode_warnings)
# `mpirun -n P pdeode batch` (tools/pdeode/batch_mpi.h); without MPI the rest still builds.
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  target_link_libraries(pdeode_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(pdeode_cli PRIVATE PDEODE_WITH_MPI=1)
else()
  message(STATUS "MPI not found: pdeode batch runs on one machine only (install libopenmpi-dev)")
  target_compile_definitions(pdeode_cli PRIVATE PDEODE_WITH_MPI=0)
endif()
# `pdeode report` and `pdeode compare` draw with these scripts; PDEODE_PLOT_REPORT_SCRIPT and
# PDEODE_PLOT_COMPARE_SCRIPT in the environment override them.
target_compile_definitions(pdeode_cli PRIVATE
  PDEODE_PLOT_REPORT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot_report.py"
  PDEODE_PLOT_COMPARE_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot_compare.py")
install(TARGETS pdeode_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(PDEODE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
