# damped_wave plugin: z_tt = c^2 z_xx - d z_t on (0, l), free/fixed/damped end at 0, input at l.
# The model is an object library of its own, so the plugin and the unit tests (tests/plugins,
# tests/backstepping) link the same compiled objects instead of compiling the model each.
add_library(damped_wave_model OBJECT damped_wave_model.cpp)
set_target_properties(damped_wave_model PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN YES)
target_include_directories(damped_wave_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(damped_wave_model PRIVATE pdeode_framework pdeode_warnings)
pdeode_add_plugin(NAME damped_wave SOURCES damped_wave_plugin.cpp $<TARGET_OBJECTS:damped_wave_model>)
target_include_directories(damped_wave PRIVATE ${PROJECT_SOURCE_DIR})
