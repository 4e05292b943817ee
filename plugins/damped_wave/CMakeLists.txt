# damped_wave plugin: z_tt = c^2 z_xx - d z_t on (0, l), free/fixed/damped end at 0, input at l.
pdeode_add_plugin_model(damped_wave)  # plugins/CMakeLists.txt
pdeode_add_plugin(NAME damped_wave SOURCES damped_wave_plugin.cpp $<TARGET_OBJECTS:damped_wave_model>)
target_include_directories(damped_wave PRIVATE ${PROJECT_SOURCE_DIR})
