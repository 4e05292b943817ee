# A robustness map as a batch: the two designs of compare_heat_dirichlet.yaml (an unstable
# oscillator through a heat rod with Dirichlet input), each run on a rod whose generator is
# scaled by (1 + δ), δ from -0.6 to 0.6 — the nominal controller on a wrong rod (Theorem 3.4).
#
#   pdeode batch scenarios/sweep_heat_dirichlet_robustness.yaml -j 2
#   pdeode report out/sweep_heat_dirichlet_robustness --x perturb.generator_scale --y decay_rate_spectrum
#
# What a reader should see: 14 runs, all complete, and a plot in which both decay rates peak at
# δ = 0 (1.1 Sylvester, 1.5 backstepping) and fall on both sides; at δ = -0.6 the Sylvester
# loop is almost at its margin (0.64 in pdeode compare: decay rate 0.02) while the backstepping
# loop (margin 0.81) still decays at 0.56.
name: sweep_heat_dirichlet_robustness
description: "Robustness map: both designs of compare_heat_dirichlet against a scaled rod generator"

plant:
  E: [[0, 1], [-1, 0.2]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [1, 0]

pde:
  plugin: diffusion
  role: actuator
  resolution: 100
  parameters:
    length: 1
    a: 1
    input_type: value       # z(1) = u
    free_end_bc: neumann    # z_x(0) = 0
    output_type: value      # the plant sees z(0)

design:
  method: sylvester         # swept below
  type: state
  controller:
    poles: [-1.5, -2]

simulation:
  t_end: 15
  dt_output: 0.02

perturb:
  generator_scale: 0       # swept below

sweep:
  mode: grid
  values:
    design.method: [sylvester, backstepping]
    perturb.generator_scale: {from: -0.6, to: 0.6, count: 7}
