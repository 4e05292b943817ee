# A string (wave equation) in the actuation path (Krstic 2009, IEEE TAC 54(6)).
#
#   plant     ẇ = E w + F z(0,t),  E = [[0, 1], [-1, 0.2]] (unstable oscillation 0.1 ± 0.995i),
#             F = [0, 1]ᵀ, y = w1
#   actuator  z_tt = z_xx on (0, 1), z_x(0) = 0 (free end at the plant), z(1) = u (Dirichlet),
#             the plant sees z(0): G(s) = 1/cosh(s); the undamped string has its spectrum
#             ±i(2k+1)π/2 on the imaginary axis
#
# What it shows. The two families do not cover the same strings. The Sylvester design needs an
# exponentially stable PDE (Assumption 3.1): this string is not, and pdeode refuses that
# column, saying why. Backstepping (docs/backstepping.md §3a) brings its own damping through the target
# system's boundary condition w_x(0) = c w_t(0) (design.backstepping.string_damping, c = 0.5),
# which puts the target string's eigenvalues on Re λ = ln|(1 − c)/(1 + c)|/2 ≈ −0.55.
# What a reader should see (`pdeode compare scenarios/compare_string.yaml`): a refused
# Sylvester column, and a backstepping loop that decays at ≈ 0.55 (the string target, slower
# than the ODE poles {-1, -1.5}). Set pde.parameters.damping > 0 (a damped string) and the
# Sylvester column runs while backstepping is refused, since G(s) is no longer 1/cosh(s).
name: compare_string
description: "Unstable oscillator behind an undamped string: backstepping applies, the Sylvester design does not"

plant:
  E: [[0, 1], [-1, 0.2]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [1, 0]

pde:
  plugin: damped_wave
  role: actuator
  resolution: 200
  parameters:
    length: 1
    speed: 1
    damping: 0
    left_boundary: free     # z_x(0) = 0 at the plant
    input: dirichlet        # z(1) = u
    output: displacement    # the plant sees z(0)

design:
  method: sylvester         # pdeode compare runs each of compare.designs
  type: state
  controller:
    poles: [-1, -1.5]
  backstepping:
    string_damping: 0.5

simulation:
  t_end: 20
  dt_output: 0.02

compare:
  designs: [sylvester, backstepping]
  margin:
    parameter: speed        # c -> c (1 + δ) in the simulated string
    max: 10
