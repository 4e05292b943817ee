# Heat actuator with a Dirichlet input (Krstic 2009, SCL 58): both design families side by side.
#
#   plant     ẇ = E w + F z(0,t),  E = [[0, 1], [-1, 0.2]] (unstable oscillation 0.1 ± 0.995i),
#             F = [0, 1]ᵀ, y = w1
#   actuator  z_t = z_xx on (0, 1), z_x(0) = 0, z(1) = u (Dirichlet), the plant sees z(0):
#             G(s) = 1/cosh(√s), a stable rod (eigenvalues -((2k+1)π/2)²)
#
# What it shows. The Dirichlet input is not admissible on L², so the Sylvester design
# (Theorem 3.4) puts the first-order filter of Remark 3.8 in front of the rod (u = x_u,
# ẋ_u = -x_u + v) and acts through it; backstepping (docs/backstepping.md §2a) acts on the rod directly.
# Both place the ODE's target poles at {-1.5, -2}; their PDE targets differ: the rod itself plus
# the filter pole -1 for Sylvester, the Neumann-Dirichlet target rod (-π²/4 ≈ -2.47) for
# backstepping.
# What a reader should see (`pdeode compare scenarios/compare_heat_dirichlet.yaml`): the two
# boundary inputs nearly coincide (∫|u|² 1.165 against 1.163, the u plot shows one curve), yet
# the spectra differ: the filter pole -1 belongs to the Sylvester loop (spectral decay rate 1.0
# against 1.5 for backstepping), weakly excited from this initial state (the trajectory fit
# gives 1.11). The margins say how far the rod's generator may be scaled (δ) before a loop
# loses stability: 0.64 for Sylvester, 0.81 for backstepping, both limited by slowing the rod.
# The filter is a choice: `--set design.input_filter=4` moves its pole to -4 (x_u' = 4 (v - x_u),
# DC gain 1), and the Sylvester loop's spectral decay rate becomes 1.5, that of its ODE poles.
name: compare_heat_dirichlet
description: "Unstable oscillator through a heat rod with Dirichlet input: Sylvester (with filter) vs backstepping"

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
  method: sylvester         # pdeode compare runs each of compare.designs
  type: state
  controller:
    poles: [-1.5, -2]

simulation:
  t_end: 15
  dt_output: 0.02

compare:
  designs: [sylvester, backstepping]
  margin:
    parameter: generator_scale   # A_h -> (1 + δ) A_h in the simulated rod
    max: 10
