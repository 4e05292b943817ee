# diffusion plugin: z_t = (a(x) z_x)_x + r(x) z with boundary input and output (see
# diffusion_model.h).
pdeode_add_plugin_model(diffusion)  # plugins/CMakeLists.txt
pdeode_add_plugin(NAME diffusion SOURCES diffusion_plugin.cpp $<TARGET_OBJECTS:diffusion_model>)
target_include_directories(diffusion PRIVATE ${PROJECT_SOURCE_DIR})
