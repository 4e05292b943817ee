# Verification of the backstepping laws and observers (framework/src/synthesis/backstepping.cpp)
# against independent references: characteristic-function identities,
# discrete closed-loop spectra on the plugin grids, the Sylvester equivalence of §6, refusals.
# The plugin models' objects are linked in (as in tests/plugins), no plugin loading needed.
pdeode_add_test(NAME backstepping_test
  SOURCES characteristic_test.cpp spectrum_test.cpp equivalence_test.cpp refusal_test.cpp
          predictor_quadrature_test.cpp
          $<TARGET_OBJECTS:transport_model>
          $<TARGET_OBJECTS:diffusion_model>
          $<TARGET_OBJECTS:damped_wave_model>)
target_include_directories(backstepping_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
