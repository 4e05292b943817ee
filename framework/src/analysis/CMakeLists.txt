# Closed-loop spectra, robustness margins and the design comparison; see framework/include/pdeode/analysis.
target_sources(pdeode_framework PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/spectrum.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/robustness.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/verification.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/regulation_check.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/compare.cpp)
# GCC 12 reports -Wuse-after-free inside Spectra's UpperHessenbergEigen (Eigen's aligned_free
# inlined into it), a false positive in the library's headers that no pragma reaches.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/spectrum.cpp TARGET_DIRECTORY pdeode_framework PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-use-after-free>")
