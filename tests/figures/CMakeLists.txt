# The plot scripts and the figure library they share (python/pdeode/figures.py, docs/figures.md)
# under pytest, on run files written by the build's host.
add_test(NAME figures.plot_scripts
  COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_figures.py)
set_tests_properties(figures.plot_scripts PROPERTIES
  TIMEOUT 600
  COST 300  # it runs pdeode compare (minutes under ASan): started early
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PDEODE_CLI=$<TARGET_FILE:pdeode_cli>;PDEODE_SOURCE_DIR=${PROJECT_SOURCE_DIR};PDEODE_PLUGIN_PATH=;MPLBACKEND=Agg")
# The curve styles, plate scales and paper options (--no-title, --size, --font-size, --window, --log).
add_test(NAME figures.paper_options
  COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_paper_options.py)
set_tests_properties(figures.paper_options PROPERTIES
  TIMEOUT 600
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PDEODE_CLI=$<TARGET_FILE:pdeode_cli>;PDEODE_SOURCE_DIR=${PROJECT_SOURCE_DIR};PDEODE_PLUGIN_PATH=;MPLBACKEND=Agg")
