// Conformance of the built-in plugins: one line per configuration (pdeode/testing/
// conformance_suite.h). Each loads the plugin from the build's plugin folder through the host and
// runs every check of plugin-check (the contract, G_h -> G and eigenvalues at the declared order,
// the unstable modes, the spectrum).
// `ctest -V -R PluginConformance` prints every report with the observed orders.
#include "pdeode/testing/conformance_suite.h"

// Configurations with an eigenvalue that A_h reproduces exactly (λ = 0: the Neumann-Neumann
// constant mode, the damped-wave rigid mode) exercise the round-off threshold of check 2, which
// scales with ‖A_h‖ (framework/include/pdeode/pde/conformance.h).

// ---- diffusion ----------------------------------------------------------------------------

// The paper's Example 5.1 rod (the defaults): z_x(0) = 0, z_x(1) = u, y = z(0),
// G(s) = 1/(sqrt(s) sinh sqrt(s)), unstable mode lambda = 0.
PDEODE_PLUGIN_CONFORMANCE(DiffusionExample51, "diffusion", {});
PDEODE_PLUGIN_CONFORMANCE(DiffusionExample51Explicit, "diffusion",
                          {{"input_type", "flux"}});

// Krstic's heat actuator: z_x(0) = 0, z(1) = u (Dirichlet input), y = z(0).
PDEODE_PLUGIN_CONFORMANCE(DiffusionKrsticHeatActuator, "diffusion",
                          {{"input_type", "value"},
                           {"free_end_bc", "neumann"},
                           {"output_type", "value"},
                           {"output_location", "free_end"}});

// Susto-Krstic: z(0) = 0, z(1) = u, y = z_x(0) (the flux at the free end).
PDEODE_PLUGIN_CONFORMANCE(DiffusionSustoKrstic, "diffusion",
                          {{"free_end_bc", "dirichlet"},
                           {"input_type", "value"},
                           {"output_type", "flux"},
                           {"output_location", "free_end"}});

// Variable coefficient: a(x) = 1 + x/2 (exact view by the order-6 shooting solve).
// at N = 100, 200).
PDEODE_PLUGIN_CONFORMANCE(DiffusionVariableCoefficient, "diffusion",
                          {{"a", "1 + 0.5*x"}});

// Variable diffusivity and reaction with a Dirichlet value input and a Robin free end.
PDEODE_PLUGIN_CONFORMANCE(DiffusionVariableRobinValueInput, "diffusion",
                          {{"a", "1 + 0.5*x"},
                           {"r", "2 - x"},
                           {"input_type", "value"},
                           {"free_end_bc", "robin"},
                           {"robin_coefficient", "0.7"}});

// Unstable reaction r = 3 on a rod of length 2 with a Dirichlet free end (one unstable mode,
// lambda = 3 - (pi/4)^2 = 2.383), flux input at the left end, output at the point x = 0.7.
PDEODE_PLUGIN_CONFORMANCE(DiffusionReactionLeftInputPointOutput, "diffusion",
                          {{"length", "2"},
                           {"r", "3"},
                           {"input_end", "left"},
                           {"free_end_bc", "dirichlet"},
                           {"output_location", "point"},
                           {"output_point", "0.7"}});

// ---- transport ----------------------------------------------------------------------------

// z_t = z_x on (0, 1), z(1) = u, y = z(0): G(s) = e^{-s}.
PDEODE_PLUGIN_CONFORMANCE(TransportDefaults, "transport", {});

// A longer, faster line: delay length/speed = 1.5.
PDEODE_PLUGIN_CONFORMANCE(TransportSpeedLength, "transport",
                          {{"speed", "2"}, {"length", "3"}});

// With reaction and the first-order scheme (declared order 1).
PDEODE_PLUGIN_CONFORMANCE(TransportReactionUpwind1, "transport",
                          {{"reaction", "0.5"}, {"scheme", "upwind1"}});

// ---- damped_wave --------------------------------------------------------------------------

// The paper's Example 5.2 sensor: absorbing end z_x(0) = z_t(0) (c k = 1), z(1) = u, y = z(0),
// G(s) = e^{-s}.
PDEODE_PLUGIN_CONFORMANCE(DampedWaveExample52, "damped_wave", {});

// Krstic's string: free end z_x(0) = 0, z(1) = u, y = z(0), G = 1/cosh(s); spectrum on the
// imaginary axis (stable_part_abscissa 0).
PDEODE_PLUGIN_CONFORMANCE(DampedWaveKrsticFreeEnd, "damped_wave", {{"left_boundary", "free"}});

// Viscous damping d > 0 with a fixed end z(0) = 0; the only nonzero output there is the slope.
PDEODE_PLUGIN_CONFORMANCE(DampedWaveFixedEndViscous, "damped_wave",
                          {{"left_boundary", "fixed"}, {"damping", "0.5"}, {"output", "slope"}});

// Damped end (not absorbing), Neumann input (rigid mode lambda = 0), velocity output, d > 0.
// N = 100, 200, 400.
PDEODE_PLUGIN_CONFORMANCE(DampedWaveNeumannRigidMode, "damped_wave",
                          {{"boundary_damping", "0.5"}, {"input", "neumann"},
                           {"output", "velocity"}, {"damping", "0.2"}, {"speed", "2"}});

// The two-port rod (m = q = 2): stable, with the constant mode unstable (r > 0), and longer.
PDEODE_PLUGIN_CONFORMANCE(HeatTwoPortDefaults, "heat_two_port", {});
PDEODE_PLUGIN_CONFORMANCE(HeatTwoPortUnstableMode, "heat_two_port", {{"reaction", "0.5"}});
PDEODE_PLUGIN_CONFORMANCE(HeatTwoPortStable, "heat_two_port",
                          {{"reaction", "-1"}, {"length", "2"}, {"diffusivity", "0.5"}});

// The rod with distributed inputs and interval outputs: the defaults (RORPack's heat_1d_3 geometry),
// its variable diffusivity with the boundary flux input, and an insulated rod whose mode λ = r > 0
// is unstable, with an output interval overlapping an input's.
PDEODE_PLUGIN_CONFORMANCE(HeatRodDefaults, "heat_rod", {});
PDEODE_PLUGIN_CONFORMANCE(HeatRodVariableDiffusivity, "heat_rod",
                          {{"a", "1+0.5*cos(5*_pi*x/2)"}, {"flux_input", "left"}});
PDEODE_PLUGIN_CONFORMANCE(HeatRodUnstableMode, "heat_rod",
                          {{"right", "neumann"}, {"r", "0.3"}, {"a", "1+x"}, {"flux_input", "right"},
                           {"inputs", "1"}, {"input1_from", "0.2"}, {"input1_to", "0.7"},
                           {"output1_from", "0.5"}, {"output1_to", "0.9"}});

// The Kelvin-Voigt cantilever (fourth order, A_h ∝ h⁻⁴): the defaults, a fluttering beam whose first
// pair is unstable (d < 0: the residue and the discrete projection of the pair), the velocity output.
PDEODE_PLUGIN_CONFORMANCE(BeamDefaults, "beam", {});
PDEODE_PLUGIN_CONFORMANCE(BeamFlutter, "beam", {{"damping", "-0.5"}});
PDEODE_PLUGIN_CONFORMANCE(BeamVelocity, "beam", {{"output", "velocity"}, {"kelvin_voigt", "0.05"}, {"stiffness", "2"}});
