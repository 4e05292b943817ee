# heat_plate plugin: z_t = a (z_xx + z_yy) + r z on a rectangle, flux input on a segment of an
# edge, output the mean of z over a segment (docs/heat-plate.md).
pdeode_add_plugin_model(heat_plate plate_modes.cpp)  # plugins/CMakeLists.txt
pdeode_add_plugin(NAME heat_plate SOURCES heat_plate_plugin.cpp $<TARGET_OBJECTS:heat_plate_model>)
target_include_directories(heat_plate PRIVATE ${PROJECT_SOURCE_DIR})
