# diffusion plugin: z_t = (a(x) z_x)_x + r(x) z with boundary input and output (see
# diffusion_model.h).
# The model is an object library of its own, so the plugin and the unit tests (tests/plugins,
# tests/backstepping) link the same compiled objects instead of compiling the model each.
add_library(diffusion_model OBJECT diffusion_model.cpp)
set_target_properties(diffusion_model PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN YES)
target_include_directories(diffusion_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(diffusion_model PRIVATE pdeode_framework pdeode_warnings)
pdeode_add_plugin(NAME diffusion SOURCES diffusion_plugin.cpp $<TARGET_OBJECTS:diffusion_model>)
target_include_directories(diffusion PRIVATE ${PROJECT_SOURCE_DIR})
