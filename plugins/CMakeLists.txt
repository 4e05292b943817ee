# One folder per PDE family; each builds a MODULE library with pdeode_add_plugin().

# pdeode_add_plugin_model(<name> [more sources]): the object library <name>_model from
# <name>_model.cpp (and the extra sources), which
# the plugin <name> and its unit tests (tests/plugins, tests/backstepping) link, so the model is
# compiled once and not once per target.
function(pdeode_add_plugin_model name)
  add_library(${name}_model OBJECT ${name}_model.cpp ${ARGN})
  set_target_properties(${name}_model PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN YES)
  target_include_directories(${name}_model PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name}_model PRIVATE pdeode_framework pdeode_warnings)
endfunction()

add_subdirectory(diffusion)
add_subdirectory(transport)
add_subdirectory(damped_wave)
add_subdirectory(heat_two_port)
add_subdirectory(heat_plate)
add_subdirectory(heat_rod)
add_subdirectory(beam)
