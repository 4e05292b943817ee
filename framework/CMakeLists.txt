# The pdeode framework library: interfaces, numerics, synthesis, simulation, storage, scenarios.
# Shared, so that the host and every plugin see one spdlog registry and one set of type_infos.
configure_file(include/pdeode/core/version.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/pdeode/core/version.h @ONLY)

add_library(pdeode_framework SHARED
  src/core/error.cpp
  src/core/expression.cpp
  src/core/logging.cpp
  src/core/memory.cpp
  src/core/spelling.cpp
  src/pde/parameters.cpp
  src/pde/conformance.cpp
  src/pde/contract.cpp
  src/pde/operator.cpp
  src/pde/driven_inputs.cpp
  src/plugin/registry.cpp
  src/plugin/checked_model.cpp
  src/plugin/call_limit.cpp
  src/scenario/scenario.cpp
  src/storage/chunk_codec.cpp
  src/storage/design_checksum.cpp
  src/storage/design_record.cpp
  src/storage/sparse_dataset.cpp
  src/storage/stored_design.cpp
  src/storage/h5_file.cpp
  src/storage/run_file.cpp
  src/storage/isolated_read.cpp
  src/storage/xdmf.cpp
  src/storage/batch_index.cpp
  src/scenario/yaml_document.cpp
)
add_library(pdeode::framework ALIAS pdeode_framework)
set_target_properties(pdeode_framework PROPERTIES
  OUTPUT_NAME pdeode
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME framework
  # Where an install puts it too: the plugins are found relative to this folder.
  LIBRARY_OUTPUT_DIRECTORY ${PDEODE_LIBRARY_BUILD_DIR})

target_include_directories(pdeode_framework PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(pdeode_framework PUBLIC cxx_std_17)
# Must be identical in every target: it changes the type boost::dll::fs::path (ODR).
target_compile_definitions(pdeode_framework
  PUBLIC BOOST_DLL_USE_STD_FS
  PRIVATE PDEODE_PLUGIN_SUBDIR="${PDEODE_PLUGIN_SUBDIR}")
target_link_libraries(pdeode_framework
  PUBLIC Boost::headers Eigen3::Eigen spdlog::spdlog ${CMAKE_DL_LIBS}
  PRIVATE yaml-cpp PkgConfig::MUPARSER hdf5::hdf5 hdf5::hdf5_hl ZLIB::ZLIB Threads::Threads nlohmann_json::nlohmann_json pdeode_warnings
          SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixsparse_shared
          SUNDIALS::sunlinsolklu_shared SUNDIALS::sunlinsolspgmr_shared
          SUNDIALS::sunnonlinsolfixedpoint_shared)

# KLU and CHOLMOD (SuiteSparse) directly: shifted solves with a low-rank update
# (src/numerics/shifted_low_rank_solver.cpp) and by the loop's blocks (src/numerics/block_shifted_solver.cpp),
# for the shift-invert spectra of the closed loop and BDF's Newton matrices.
find_path(PDEODE_KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(PDEODE_KLU_LIBRARY klu REQUIRED)
find_library(PDEODE_CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(PDEODE_SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
target_include_directories(pdeode_framework PRIVATE ${PDEODE_KLU_INCLUDE_DIR})
target_link_libraries(pdeode_framework PRIVATE ${PDEODE_KLU_LIBRARY} ${PDEODE_CHOLMOD_LIBRARY}
                      ${PDEODE_SUITESPARSECONFIG_LIBRARY})

add_subdirectory(src/analysis)
add_subdirectory(src/batch)
add_subdirectory(src/numerics)
add_subdirectory(src/simulation)
add_subdirectory(src/synthesis)
