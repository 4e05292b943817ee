# cmake -P script run by the test conformance.install.relocatable: installs this build into a
# fresh prefix, moves the prefix elsewhere and uses it from there as a plugin author would, so
# the test fails whenever an install depends on the build tree, the source tree or the place it
# was installed to.
#
#  1. `cmake --install BUILD_DIR --prefix WORK_DIR/staged`; every path in the install manifest is
#     under that prefix, the installed headers hold version.h and no version.h.in (no *.in at
#     all), the expected files are there, and no installed file names SOURCE_ROOT or BUILD_DIR
#     (ELF files only with SCAN_BINARIES: debug information names the source files by design);
#  2. the prefix is moved to WORK_DIR/moved: everything below runs from there;
#  3. `<prefix>/bin/pdeode plugins` lists diffusion, transport and damped_wave from
#     <prefix>/<libdir>/pdeode/plugins (none from the build's plugin folder);
#  4. tests/external_plugin is configured and built against <prefix>/<libdir>/cmake/pdeode, with
#     its conformance tests (pdeode_add_conformance_test) and this build's compiler and flags
#     (build_external_plugin.cmake), and those tests pass under ctest;
#  5. the installed host's plugin-check passes for the external plugin;
#  6. the installed host runs the Example 5.1 scenario and writes its run file;
#  7. `pdeode report --x --y` starts the plot script from <prefix>/share/pdeode (PDEODE_PYTHON is
#     set to `echo`, which prints the command instead of drawing);
#  8. with PYTHON_PACKAGE_DIR (the build has the Python module): `import pdeode` from
#     <prefix>/PYTHON_PACKAGE_DIR designs Example 5.1 with the prefix's plugins and prints K.
#
# Variables: BUILD_DIR SOURCE_ROOT WORK_DIR LIBDIR BINDIR DATADIR INCLUDEDIR SCAN_BINARIES and
#            those of build_external_plugin.cmake: GENERATOR BUILD_TYPE CXX_COMPILER CXX_FLAGS
#            EXE_LINKER_FLAGS SHARED_LINKER_FLAGS MODULE_LINKER_FLAGS; optional PYTHON and
#            PYTHON_PACKAGE_DIR (relative to the prefix)
foreach(required BUILD_DIR SOURCE_ROOT WORK_DIR LIBDIR BINDIR DATADIR INCLUDEDIR)
  if(NOT DEFINED ${required} OR "${${required}}" STREQUAL "")
    message(FATAL_ERROR "install_and_use.cmake: -D${required}=... is required")
  endif()
endforeach()

string(TIMESTAMP started "%s")
set(staged ${WORK_DIR}/staged)
set(prefix ${WORK_DIR}/moved)
set(external ${WORK_DIR}/external_build)
set(manifest ${BUILD_DIR}/install_manifest.txt)
set(saved_manifest ${WORK_DIR}/install_manifest.before_test.txt)
file(MAKE_DIRECTORY ${WORK_DIR})
file(REMOVE_RECURSE ${staged} ${prefix})

# What the user's environment might point at must not help the installed host.
foreach(variable PDEODE_PLUGIN_PATH PDEODE_PLOT_REPORT_SCRIPT PDEODE_PLOT_COMPARE_SCRIPT
                 PDEODE_PYTHON LD_LIBRARY_PATH)
  unset(ENV{${variable}})
endforeach()

function(fail)
  list(JOIN ARGN "" text)
  message(FATAL_ERROR "install test: ${text}")
endfunction()

# Runs a command; fails with its output unless it exits 0. The output is left in `output`.
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT result EQUAL 0)
    list(JOIN ARGN " " command)
    fail("${what} failed (${result})\n$ ${command}\n${out}")
  endif()
  message(STATUS "install test: ${what} ok")
  set(output "${out}" PARENT_SCOPE)
endfunction()

# A path as a regular expression matching itself.
function(regex_escape text out_var)
  string(REGEX REPLACE "([][+.*()^$?|\\\\{}])" "\\\\\\1" escaped "${text}")
  set(${out_var} "${escaped}" PARENT_SCOPE)
endfunction()

# ---- 1. install --------------------------------------------------------------------------------
# `cmake --install` writes BUILD_DIR/install_manifest.txt: keep the one of a real install (an
# uninstall reads it) and put it back even if this install fails. A run killed here leaves it in
# WORK_DIR, so it is restored first.
if(EXISTS ${saved_manifest} AND NOT EXISTS ${manifest})
  file(RENAME ${saved_manifest} ${manifest})
endif()
if(EXISTS ${manifest})
  file(RENAME ${manifest} ${saved_manifest})
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${staged}
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(EXISTS ${manifest})
  file(RENAME ${manifest} ${WORK_DIR}/install_manifest.txt)
endif()
if(EXISTS ${saved_manifest})
  file(RENAME ${saved_manifest} ${manifest})
endif()
if(NOT result EQUAL 0)
  fail("cmake --install failed (${result})\n${out}")
endif()
if(NOT EXISTS ${WORK_DIR}/install_manifest.txt)
  fail("cmake --install wrote no install_manifest.txt")
endif()
message(STATUS "install test: installed into ${staged}")

file(STRINGS ${WORK_DIR}/install_manifest.txt installed)
list(LENGTH installed count)
if(count EQUAL 0)
  fail("the install manifest is empty")
endif()
foreach(file ${installed})
  string(FIND "${file}" "${staged}/" at)
  if(NOT at EQUAL 0)
    fail("installed outside the prefix ${staged}: ${file}")
  endif()
  if(file MATCHES "\\.in$")
    fail("a configure template was installed: ${file}")
  endif()
endforeach()
file(GLOB_RECURSE templates ${staged}/*.in)
if(templates)
  fail("configure templates under the prefix: ${templates}")
endif()

set(expected
  ${BINDIR}/pdeode
  ${LIBDIR}/pdeode/plugins/diffusion.so
  ${LIBDIR}/pdeode/plugins/transport.so
  ${LIBDIR}/pdeode/plugins/damped_wave.so
  ${LIBDIR}/cmake/pdeode/pdeodeConfig.cmake
  ${LIBDIR}/cmake/pdeode/PdeodePlugin.cmake
  ${INCLUDEDIR}/pdeode/core/version.h
  ${INCLUDEDIR}/pdeode/testing/conformance_suite.h
  ${DATADIR}/pdeode/plot_report.py
  ${DATADIR}/pdeode/plot_compare.py
  ${DATADIR}/pdeode/plot.py
  ${DATADIR}/pdeode/pdeode_figures.py)
foreach(file ${expected})
  if(NOT EXISTS ${staged}/${file})
    fail("not installed: <prefix>/${file}")
  endif()
endforeach()

# No installed file may name the trees it came from (the build dir may lie inside the source
# dir; both are searched). file(STRINGS) reads the printable runs of binaries too.
regex_escape("${SOURCE_ROOT}" source_pattern)
regex_escape("${BUILD_DIR}" build_pattern)
set(scanned 0)
foreach(file ${installed})
  if(IS_SYMLINK ${file})
    continue()
  endif()
  file(READ ${file} magic LIMIT 4 HEX)
  if(magic STREQUAL "7f454c46" AND NOT SCAN_BINARIES)
    continue()
  endif()
  file(STRINGS ${file} hits REGEX "${source_pattern}|${build_pattern}")
  if(hits)
    list(GET hits 0 first)
    fail("${file} names the source or build tree: ${first}")
  endif()
  math(EXPR scanned "${scanned} + 1")
endforeach()
message(STATUS "install test: ${count} files under the prefix, ${scanned} scanned for tree paths")

# ---- 2. move the prefix: nothing may depend on where it was installed --------------------------
file(RENAME ${staged} ${prefix})
file(REAL_PATH ${prefix} real_prefix)
regex_escape("${real_prefix}" prefix_pattern)
set(pdeode ${prefix}/${BINDIR}/pdeode)

# ---- 3. the installed host finds the built-in plugins inside the prefix ------------------------
run_step("pdeode plugins" ${pdeode} plugins)
foreach(plugin diffusion transport damped_wave heat_two_port heat_rod beam)
  if(NOT output MATCHES "(^|\n)${plugin} +[^ ]+ +${prefix_pattern}/${LIBDIR}/pdeode/plugins/${plugin}\\.so")
    fail("'pdeode plugins' does not list ${plugin} from ${real_prefix}/${LIBDIR}/pdeode/plugins:\n"
         "${output}")
  endif()
endforeach()
file(REAL_PATH ${BUILD_DIR} real_build)
string(FIND "${output}" "${real_build}/${LIBDIR}/pdeode/plugins" from_build)
if(NOT from_build EQUAL -1)
  fail("the installed host loaded plugins from the build tree:\n${output}")
endif()

# ---- 4. an out-of-tree plugin and its conformance tests against the installed package ----------
set(plugin_file ${external}/example_lag.so)
run_step("build tests/external_plugin against the prefix" ${CMAKE_COMMAND}
  -DSOURCE_DIR=${SOURCE_ROOT}/tests/external_plugin
  -DBINARY_DIR=${external}
  -DPDEODE_DIR=${prefix}/${LIBDIR}/cmake/pdeode
  -DPLUGIN_FILE=${plugin_file}
  -DCONFIGURE_ARGS=-DEXAMPLE_LAG_BUILD_TESTS=ON
  -DGENERATOR=${GENERATOR}
  -DBUILD_TYPE=${BUILD_TYPE}
  -DCXX_COMPILER=${CXX_COMPILER}
  "-DCXX_FLAGS=${CXX_FLAGS}"
  "-DEXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}"
  "-DSHARED_LINKER_FLAGS=${SHARED_LINKER_FLAGS}"
  "-DMODULE_LINKER_FLAGS=${MODULE_LINKER_FLAGS}"
  -P ${CMAKE_CURRENT_LIST_DIR}/build_external_plugin.cmake)
run_step("the external conformance tests" ${CMAKE_CTEST_COMMAND} --test-dir ${external}
         --no-tests=error --output-on-failure)
if(NOT output MATCHES "100% tests passed, 0 tests failed out of 2")
  fail("expected the 2 conformance tests of example_lag to pass:\n${output}")
endif()

# ---- 5. the installed host checks the external plugin ------------------------------------------
run_step("pdeode plugin-check example_lag" ${pdeode} --plugin-path ${plugin_file}
         plugin-check example_lag)

# ---- 6. a scenario from start to run file with the installed host ------------------------------
set(run_file ${WORK_DIR}/ex51.h5)
run_step("pdeode run natarajan_ex51.yaml" ${pdeode} run ${SOURCE_ROOT}/scenarios/natarajan_ex51.yaml
         -o ${run_file} --force --set simulation.t_end=2)
if(NOT EXISTS ${run_file})
  fail("pdeode run succeeded but wrote no ${run_file}:\n${output}")
endif()

# ---- 7. the plot scripts come from the prefix --------------------------------------------------
find_program(echo_program echo REQUIRED)
file(WRITE ${WORK_DIR}/report/summary.csv "run_id,k,status,message,m\nx,1,complete,,0.5\n")
set(ENV{PDEODE_PYTHON} ${echo_program})
run_step("pdeode report --x k --y m" ${pdeode} report ${WORK_DIR}/report --x k --y m)
unset(ENV{PDEODE_PYTHON})
if(NOT output MATCHES "${prefix_pattern}/${DATADIR}/pdeode/plot_report\\.py ")
  fail("pdeode report did not start ${real_prefix}/${DATADIR}/pdeode/plot_report.py:\n${output}")
endif()

# ---- 8. the Python module from the prefix ------------------------------------------------------
if(PYTHON_PACKAGE_DIR)
  set(ENV{PYTHONPATH} ${prefix}/${PYTHON_PACKAGE_DIR})
  # One statement per line: a `;` would split the argument into a CMake list.
  string(CONCAT program "import pdeode\nd = pdeode.design('${SOURCE_ROOT}/scenarios/natarajan_ex51.yaml')\n"
              "print(pdeode.__file__)\nprint(pdeode.plugins()[0].file)\n"
              "print('K =', ' '.join(f'{k:.6f}' for k in d.K.ravel()))\n")
  run_step("python3: import pdeode, design Example 5.1" ${PYTHON} -c "${program}")
  unset(ENV{PYTHONPATH})
  if(NOT output MATCHES "${prefix_pattern}/${PYTHON_PACKAGE_DIR}/pdeode/__init__\\.py")
    fail("import pdeode did not load the package from the prefix:\n${output}")
  endif()
  if(NOT output MATCHES "\n${prefix_pattern}/${LIBDIR}/pdeode/plugins/")
    fail("the installed Python module loaded plugins from outside the prefix:\n${output}")
  endif()
  if(NOT output MATCHES "K = 2\\.522576 -1\\.360868 -3\\.272576")
    fail("the installed Python module did not print Example 5.1's K = [2.522576, -1.360868, -3.272576]:\n${output}")
  endif()
endif()

string(TIMESTAMP finished "%s")
math(EXPR seconds "${finished} - ${started}")
message(STATUS "install test: the moved prefix works (${seconds} s)")
