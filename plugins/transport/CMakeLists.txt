# transport plugin: z_t = c z_x + r z on (0, l), inflow z(l) = u, output z(0).
# The model is an object library of its own, so the plugin and the unit tests (tests/plugins,
# tests/backstepping) link the same compiled objects instead of compiling the model each.
add_library(transport_model OBJECT transport_model.cpp)
set_target_properties(transport_model PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN YES)
target_include_directories(transport_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transport_model PRIVATE pdeode_framework pdeode_warnings)
pdeode_add_plugin(NAME transport SOURCES transport_plugin.cpp $<TARGET_OBJECTS:transport_model>)
target_include_directories(transport PRIVATE ${PROJECT_SOURCE_DIR})
