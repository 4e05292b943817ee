# transport plugin: z_t = c z_x + r z on (0, l), inflow z(l) = u, output z(0).
pdeode_add_plugin_model(transport)  # plugins/CMakeLists.txt
pdeode_add_plugin(NAME transport SOURCES transport_plugin.cpp $<TARGET_OBJECTS:transport_model>)
target_include_directories(transport PRIVATE ${PROJECT_SOURCE_DIR})
