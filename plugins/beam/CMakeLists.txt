# beam plugin: the Kelvin-Voigt Euler-Bernoulli beam, clamped or pinned, with a tip force or moment
# (a fourth-order operator; see beam_model.h).
pdeode_add_plugin_model(beam)  # plugins/CMakeLists.txt
pdeode_add_plugin(NAME beam SOURCES beam_plugin.cpp $<TARGET_OBJECTS:beam_model>)
target_include_directories(beam PRIVATE ${PROJECT_SOURCE_DIR})
