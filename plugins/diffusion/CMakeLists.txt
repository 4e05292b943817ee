# diffusion plugin: z_t = (a(x) z_x)_x + r(x) z with boundary input and output (see
# diffusion_model.h). The model is a separate file so the unit tests compile it directly.
pdeode_add_plugin(NAME diffusion SOURCES diffusion_plugin.cpp diffusion_model.cpp)
target_include_directories(diffusion PRIVATE ${PROJECT_SOURCE_DIR})
