# Verification of the backstepping laws and observers (framework/src/synthesis/backstepping.cpp)
# against independent references: characteristic-function identities,
# discrete closed-loop spectra on the plugin grids, the Sylvester equivalence of §6, refusals.
# The plugin models are compiled in (as in tests/plugins), no plugin loading needed.
pdeode_add_test(NAME backstepping_test
  SOURCES characteristic_test.cpp spectrum_test.cpp equivalence_test.cpp refusal_test.cpp
          predictor_quadrature_test.cpp
          ${PROJECT_SOURCE_DIR}/plugins/transport/transport_model.cpp
          ${PROJECT_SOURCE_DIR}/plugins/diffusion/diffusion_model.cpp
          ${PROJECT_SOURCE_DIR}/plugins/damped_wave/damped_wave_model.cpp)
target_include_directories(backstepping_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
