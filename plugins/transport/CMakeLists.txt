# transport plugin: z_t = c z_x + r z on (0, l), inflow z(l) = u, output z(0).
pdeode_add_plugin(NAME transport
  SOURCES transport_plugin.cpp transport_model.cpp)
target_include_directories(transport PRIVATE ${PROJECT_SOURCE_DIR})
