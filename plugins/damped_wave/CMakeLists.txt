# damped_wave plugin: z_tt = c^2 z_xx - d z_t on (0, l), free/fixed/damped end at 0, input at l.
pdeode_add_plugin(NAME damped_wave
  SOURCES damped_wave_plugin.cpp damped_wave_model.cpp)
target_include_directories(damped_wave PRIVATE ${PROJECT_SOURCE_DIR})
