# heat_rod plugin: the rod with distributed inputs and interval-average outputs (see heat_rod_model.h).
pdeode_add_plugin_model(heat_rod)  # plugins/CMakeLists.txt
pdeode_add_plugin(NAME heat_rod SOURCES heat_rod_plugin.cpp $<TARGET_OBJECTS:heat_rod_model>)
target_include_directories(heat_rod PRIVATE ${PROJECT_SOURCE_DIR})
