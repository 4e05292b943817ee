# Unit tests of the beam plugin's model: the boundary system against static closed forms, the
# cantilever's closed form at |s| up to 1e6, modal expansions, the frequency roots, bad input.
pdeode_add_test(NAME beam_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/beam_test.cpp
          $<TARGET_OBJECTS:beam_model>)
target_include_directories(beam_test PRIVATE ${PROJECT_SOURCE_DIR})
