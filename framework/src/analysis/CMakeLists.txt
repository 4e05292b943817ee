# Closed-loop spectra, robustness margins and the design comparison; see framework/include/pdeode/analysis.
target_sources(pdeode_framework PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/spectrum.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/robustness.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/verification.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/compare.cpp)
