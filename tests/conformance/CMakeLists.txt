# The reusable plugin conformance suite (conformance_suite.h, header-only) applied to the
# built-in plugins, the out-of-tree plugin example (tests/external_plugin) built against this
# build tree's exported CMake package and checked by the host, and the same example with its
# conformance tests built against an installed (and then moved) prefix.

# ---- built-in plugins: one PDEODE_PLUGIN_CONFORMANCE line per configuration -------------------
# Through the same CMake function an out-of-tree plugin uses (cmake/PdeodePlugin.cmake).
pdeode_add_conformance_test(NAME builtin_conformance_test SOURCES builtin_conformance_test.cpp
                            PLUGINS diffusion transport damped_wave heat_two_port heat_rod beam)

# ---- the out-of-tree example plugin ------------------------------------------------------------
set(PDEODE_EXTERNAL_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR}/external_build)
set(PDEODE_EXTERNAL_PLUGIN ${PDEODE_EXTERNAL_BUILD_DIR}/example_lag${CMAKE_SHARED_MODULE_SUFFIX})

# 1. Configure and build it like a user would: find_package(pdeode) + pdeode_add_plugin, with
#    pdeode_DIR = this build dir. Same compiler (the host checks the build fingerprint), same
#    build type and flags (an ASan host needs an ASan-linked plugin).
add_test(NAME conformance.external_plugin.build
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/tests/external_plugin
    -DBINARY_DIR=${PDEODE_EXTERNAL_BUILD_DIR}
    -DPDEODE_DIR=${PROJECT_BINARY_DIR}
    -DPLUGIN_FILE=${PDEODE_EXTERNAL_PLUGIN}
    -DGENERATOR=${CMAKE_GENERATOR}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DEXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    "-DSHARED_LINKER_FLAGS=${CMAKE_SHARED_LINKER_FLAGS}"
    "-DMODULE_LINKER_FLAGS=${CMAKE_MODULE_LINKER_FLAGS}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/build_external_plugin.cmake)
set_tests_properties(conformance.external_plugin.build PROPERTIES
  FIXTURES_SETUP pdeode_external_plugin
  TIMEOUT 240)  # a first build compiles one file; later runs are incremental

# 2. The host loads it (descriptor, fingerprint, factory) and lists its schema.
add_test(NAME conformance.external_plugin.listed
  COMMAND $<TARGET_FILE:pdeode_cli> --plugin-path ${PDEODE_EXTERNAL_PLUGIN} plugins --verbose)
set_tests_properties(conformance.external_plugin.listed PROPERTIES
  FIXTURES_REQUIRED pdeode_external_plugin
  PASS_REGULAR_EXPRESSION "example_lag +1\\.0\\.0[^\n]*example_lag\\.so.*diffusivity"
  FAIL_REGULAR_EXPRESSION "pdeode: error|was built differently|does not match this host")

# 3. `pdeode plugin-check` passes for its defaults and for a non-default configuration.
add_test(NAME conformance.external_plugin.check
  COMMAND $<TARGET_FILE:pdeode_cli> --plugin-path ${PDEODE_EXTERNAL_PLUGIN}
          plugin-check example_lag)
add_test(NAME conformance.external_plugin.check_mean
  COMMAND $<TARGET_FILE:pdeode_cli> --plugin-path ${PDEODE_EXTERNAL_PLUGIN}
          plugin-check example_lag --set output=mean --set length=2 --set diffusivity=0.5)
set_tests_properties(conformance.external_plugin.check conformance.external_plugin.check_mean
  PROPERTIES FIXTURES_REQUIRED pdeode_external_plugin)

# 4. The same plugin through the one-line GoogleTest suite, loaded from its file
#    (PDEODE_PLUGIN_CONFORMANCE_AT). Its tests need the fixture above, so no pdeode_add_test.
add_executable(external_conformance_test external_conformance_test.cpp)
target_link_libraries(external_conformance_test PRIVATE pdeode_framework pdeode_warnings
                      GTest::gtest GTest::gtest_main)
target_include_directories(external_conformance_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(external_conformance_test PRIVATE
  PDEODE_TEST_PLUGIN_DIR="${PDEODE_PLUGIN_BUILD_DIR}"
  PDEODE_EXTERNAL_PLUGIN_FILE="${PDEODE_EXTERNAL_PLUGIN}")
gtest_discover_tests(external_conformance_test DISCOVERY_TIMEOUT 60
  TEST_PREFIX "external."
  PROPERTIES FIXTURES_REQUIRED pdeode_external_plugin)

# ---- an installed prefix -----------------------------------------------------------------------
# Installs this build, moves the prefix and uses it from there: its host, its plugins, its plot
# scripts, and tests/external_plugin with its conformance tests built against it
# (install_and_use.cmake says what is checked). Debug information names the source files by
# design, so installed binaries are searched for tree paths only in builds without it.
set(pdeode_scan_binaries OFF)
if(CMAKE_BUILD_TYPE MATCHES "^(Release|MinSizeRel)$" AND NOT CMAKE_CXX_FLAGS MATCHES "(^| )-g")
  set(pdeode_scan_binaries ON)
endif()
add_test(NAME conformance.install.relocatable
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_ROOT=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
    -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
    -DBINDIR=${CMAKE_INSTALL_BINDIR}
    -DDATADIR=${CMAKE_INSTALL_DATADIR}
    -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
    -DSCAN_BINARIES=${pdeode_scan_binaries}
    -DGENERATOR=${CMAKE_GENERATOR}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DEXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    "-DSHARED_LINKER_FLAGS=${CMAKE_SHARED_LINKER_FLAGS}"
    "-DMODULE_LINKER_FLAGS=${CMAKE_MODULE_LINKER_FLAGS}"
    -DPYTHON=${PDEODE_PYTHON_EXECUTABLE}
    -DPYTHON_PACKAGE_DIR=${PDEODE_PYTHON_PACKAGE_INSTALL_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_use.cmake)
set_tests_properties(conformance.install.relocatable PROPERTIES
  TIMEOUT 300)  # a first run compiles the plugin and its GoogleTest suite; later runs relink
# ---- plugins with one deliberate defect each (tests/verification/lumped_mass_rod.cpp) ----------
# One source, one plugin per defect, all in their own folder so no other test sees them. Each must
# be caught: by plugin-check (and the GoogleTest kit), and where it breaks the contract by the
# host in every command (exit 2, naming the plugin and the method). Defect 3 is an honest
# first-order scheme declared as such: it must pass.
set(PDEODE_FLAWED_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/flawed_plugins)
set(PDEODE_FLAWED_PLUGINS)
foreach(defect IN ITEMS 1:mass_in_g 2:reaction_sign 3:first_order 4:eigenvalues
                        5:abscissa_doubled 6:b_shape 7:nonfinite_g 8:asymmetric_gram 9:input_map_shape)
  string(REPLACE ":" ";" parts ${defect})
  list(GET parts 0 number)
  list(GET parts 1 name)
  pdeode_add_plugin(NAME lumped_mass_rod_${name}
    SOURCES ${PROJECT_SOURCE_DIR}/tests/verification/lumped_mass_rod.cpp
    OUTPUT_DIRECTORY ${PDEODE_FLAWED_PLUGIN_DIR})
  target_compile_definitions(lumped_mass_rod_${name} PRIVATE LUMPED_MASS_ROD_DEFECT=${number})
  list(APPEND PDEODE_FLAWED_PLUGINS lumped_mass_rod_${name})
endforeach()
# The correct plugin as well, in the same folder, so the tests compare like with like.
pdeode_add_plugin(NAME lumped_mass_rod_correct
  SOURCES ${PROJECT_SOURCE_DIR}/tests/verification/lumped_mass_rod.cpp
  OUTPUT_DIRECTORY ${PDEODE_FLAWED_PLUGIN_DIR})
list(APPEND PDEODE_FLAWED_PLUGINS lumped_mass_rod_correct)

pdeode_add_test(NAME flawed_plugin_test SOURCES flawed_plugin_test.cpp LIBS hdf5::hdf5 nlohmann_json::nlohmann_json)
target_compile_definitions(flawed_plugin_test PRIVATE
  PDEODE_FLAWED_PLUGIN_DIR="${PDEODE_FLAWED_PLUGIN_DIR}"
  PDEODE_CLI="$<TARGET_FILE:pdeode_cli>"
  PDEODE_SIM_FIXTURE_DIR="${PROJECT_SOURCE_DIR}/tests/simulation/fixtures")
add_dependencies(flawed_plugin_test ${PDEODE_FLAWED_PLUGINS} pdeode_cli)

# ---- every built-in plugin passes plugin-check --each (each choice value, each real parameter
# off its default): a defect that vanishes at the defaults would show here.
# The string at N = 50, 100, 200 rather than its default 100, 200, 400: the dense spectra of
# 2N states make the default eight times slower (six minutes under ASan), and the orders already
# hold there.
set(each_resolutions_damped_wave -N 50 -N 100 -N 200)
# The plate at N = 6, 12, 24 (up to 625 states) rather than 8, 16, 32: the same orders, a quarter
# of the time in the dense spectra.
# Without the pairs of choice changes: the plate's four edges, two inputs and two outputs make
# 220 pairs (50 s in release, over 10 minutes under ASan); the 1-D plugins keep them.
set(each_resolutions_heat_plate -N 6 -N 12 -N 24 --no-pairs)
foreach(plugin IN ITEMS diffusion transport damped_wave heat_two_port heat_plate heat_rod beam)
  add_test(NAME conformance.each.${plugin}
    COMMAND $<TARGET_FILE:pdeode_cli> plugin-check ${plugin} --each ${each_resolutions_${plugin}})
  set_tests_properties(conformance.each.${plugin} PROPERTIES
    PASS_REGULAR_EXPRESSION "configurations: [0-9]+ passed, 0 failed"
    TIMEOUT 600
    COST 500)  # among the longest: started first (tests/CMakeLists.txt, pdeode_add_test)
endforeach()

# The galloping cable (damped_wave with Kelvin–Voigt damping and d < 0, scenarios/galloping_cable.yaml):
# its two complex unstable pairs are checked by their residue and by the framework's discrete
# real-form projection, around that configuration (the --each above cannot reach it: it needs
# two choices changed at once).
add_test(NAME conformance.each.galloping_cable
  COMMAND $<TARGET_FILE:pdeode_cli> plugin-check damped_wave --each -N 50 -N 100 -N 200
          --set kelvin_voigt=0.02 --set damping=-0.6 --set left_boundary=fixed --set input=neumann
          --set output=slope)
set_tests_properties(conformance.each.galloping_cable PROPERTIES
  PASS_REGULAR_EXPRESSION "configurations: [0-9]+ passed, 0 failed, 0 not supported"
  TIMEOUT 600)

# ---- planted author mistakes (tests/conformance/planted): each must be named by plugin-check ---
set(PLANTED_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/planted)
pdeode_add_plugin(NAME planted_rod SOURCES planted/planted_rod.cpp OUTPUT_DIRECTORY ${PLANTED_PLUGIN_DIR})
set(planted_none_args --each)
set(planted_none_expect "configurations: [0-9]+ passed, 0 failed")
set(planted_sign_off_default_args --each)
set(planted_sign_off_default_expect "reaction=-[0-9.]+[^\n]*\n([^\n]*\n)*[^\n]*observed order")
set(planted_ill_posed_args --each)
set(planted_ill_posed_expect "diffusivity=-[0-9.]+[^\n]*\n([^\n]*\n)*[^\n]*well-posedness: max Re sigma\\(A_h\\) grows with the resolution")
set(planted_abscissa_twice_args)
set(planted_abscissa_twice_expect "spectrum: max Re sigma\\(A_h\\) = [^\n]* exceeds the declared abscissa")
set(planted_eigenvalue_typo_args)
set(planted_eigenvalue_typo_expect "eigenvalue -2\\.46[0-9]*[^\n]*converges at order [-0-9.]+, below the declared 2")
set(planted_coupling_doubled_args --each)
set(planted_coupling_doubled_expect "reaction=10[^\n]*\n([^\n]*\n)*[^\n]*unstable mode [0-9.]+: the residue of G there differs")
foreach(mistake none sign_off_default ill_posed abscissa_twice eigenvalue_typo coupling_doubled)
  add_test(NAME conformance.planted.${mistake}
    COMMAND $<TARGET_FILE:pdeode_cli> --plugin-path ${PLANTED_PLUGIN_DIR} plugin-check planted_rod
            --set mistake=${mistake} ${planted_${mistake}_args} -N 25 -N 50 -N 100)
  set_tests_properties(conformance.planted.${mistake} PROPERTIES
    PASS_REGULAR_EXPRESSION "${planted_${mistake}_expect}" TIMEOUT 120)
endforeach()

# ---- the beam's designs at the resolutions a stiff operator used to break (docs/writing-a-plugin.md):
# the appendage at N = 100, 200, 400, the fluttering beam, whose pair is moved, at 100, 200, and the
# hinged arm, whose rigid rotation (eigenvalue 0) is moved, at 100, 200, 400.
foreach(case IN ITEMS appendage:100 appendage:200 appendage:400 flutter:100 flutter:200 hinged:100 hinged:200
                      hinged:400)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 scenario)
  list(GET parts 1 resolution)
  add_test(NAME conformance.beam_${scenario}.N${resolution}
    COMMAND $<TARGET_FILE:pdeode_cli> design ${PROJECT_SOURCE_DIR}/scenarios/beam_${scenario}.yaml
            --set pde.resolution=${resolution} --strict)
  set_tests_properties(conformance.beam_${scenario}.N${resolution} PROPERTIES
    PASS_REGULAR_EXPRESSION "verification: ok" TIMEOUT 120)
endforeach()
