# A real plugin and four deliberately broken ones, built into their own folder (never the
# build's plugin folder, so `pdeode plugins` does not see them).
set(ABI_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)

pdeode_add_plugin(NAME abi_good SOURCES good_plugin.cpp OUTPUT_DIRECTORY ${ABI_PLUGIN_DIR})
pdeode_add_plugin(NAME abi_wrong_version SOURCES wrong_version_plugin.cpp
                  OUTPUT_DIRECTORY ${ABI_PLUGIN_DIR})
pdeode_add_plugin(NAME abi_missing_factory SOURCES missing_factory_plugin.cpp
                  OUTPUT_DIRECTORY ${ABI_PLUGIN_DIR})
pdeode_add_plugin(NAME abi_throwing_factory SOURCES throwing_factory_plugin.cpp
                  OUTPUT_DIRECTORY ${ABI_PLUGIN_DIR})
# A shared library that is no plugin at all.
add_library(abi_not_a_plugin MODULE not_a_plugin.cpp)
set_target_properties(abi_not_a_plugin PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${ABI_PLUGIN_DIR})

# Plugins whose code throws what is not a std::exception, declares a parameter twice or reads one
# it did not declare (hostile_plugin.cpp, one fault per build), in a folder of their own.
set(HOSTILE_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/hostile)
foreach(kind 1 2 3 4 5)
  pdeode_add_plugin(NAME abi_hostile_${kind} SOURCES hostile_plugin.cpp OUTPUT_DIRECTORY ${HOSTILE_PLUGIN_DIR})
  target_compile_definitions(abi_hostile_${kind} PRIVATE HOSTILE_KIND=${kind})
endforeach()

pdeode_add_test(NAME plugin_abi_test SOURCES registry_test.cpp)
target_compile_definitions(plugin_abi_test PRIVATE ABI_PLUGIN_DIR="${ABI_PLUGIN_DIR}"
                           HOSTILE_PLUGIN_DIR="${HOSTILE_PLUGIN_DIR}")
add_dependencies(plugin_abi_test abi_good abi_wrong_version abi_missing_factory
                 abi_throwing_factory abi_not_a_plugin abi_hostile_1 abi_hostile_2 abi_hostile_3 abi_hostile_4 abi_hostile_5)

# Plugins whose code never returns (hostile_plugin.cpp, kinds 6 and 7), in a folder no scan of
# the hostile folder reaches, checked through the real command line.
set(HANGING_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/hanging)
foreach(kind 6 7)
  pdeode_add_plugin(NAME abi_hostile_${kind} SOURCES hostile_plugin.cpp OUTPUT_DIRECTORY ${HANGING_PLUGIN_DIR})
  target_compile_definitions(abi_hostile_${kind} PRIVATE HOSTILE_KIND=${kind})
endforeach()
pdeode_add_test(NAME plugin_timeout_test SOURCES plugin_timeout_test.cpp LIBS hdf5::hdf5)
target_compile_definitions(plugin_timeout_test PRIVATE PDEODE_CLI="$<TARGET_FILE:pdeode_cli>"
                           HANGING_PLUGIN_DIR="${HANGING_PLUGIN_DIR}"
                           PDEODE_SIM_FIXTURE_DIR="${PROJECT_SOURCE_DIR}/tests/simulation/fixtures")
add_dependencies(plugin_timeout_test pdeode_cli abi_hostile_6 abi_hostile_7)
