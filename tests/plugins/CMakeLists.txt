# Unit tests of the built-in plugins' models (closed forms, discretizations, bad parameters).
# Each plugin folder contributes its own file; see tests/plugins/<plugin>.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/diffusion.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/transport.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/damped_wave.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/heat_plate.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/heat_rod.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/beam.cmake OPTIONAL)
