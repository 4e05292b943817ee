# The design methods (synthesis/design.h): the Sylvester-equation designs (paper, Sections 3-4)
# and the backstepping laws; see framework/include/pdeode/synthesis.
target_sources(pdeode_framework PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/cascade.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/discrete_cascade.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/problem.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/regulation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/realization.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gain.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/design.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/design_methods.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sylvester_design.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sylvester_method.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/backstepping.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/backstepping_method.cpp)
