# A flexible appendage driving an oscillator: Example 5.1's oscillator w'' = -w + y, its input y the
# tip displacement of a Kelvin-Voigt cantilever that the controller pushes at the tip (the beam
# plugin, a fourth-order operator: A_h grows like h^-4). The beam is stable (abscissa -0.112, its
# first mode); the design places the oscillator's poles through it.
#
#   PDE   w_tt + 0.1 w_t + (w + 0.01 w_t)_xxxx = 0 on (0, 1), clamped at 0, tip force u, y = w(1)
#   ODE   w1' = w2, w2' = -w1 + y
name: beam_appendage
description: "Example 5.1's oscillator driven through a Kelvin-Voigt cantilever (tip force in, tip displacement out)"

plant:
  E: [[0, 1], [-1, 0]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [1, 1]

pde:
  plugin: beam
  role: actuator
  resolution: 100
  parameters:
    stiffness: 1
    kelvin_voigt: 0.01
    damping: 0.1

design:
  method: sylvester
  type: state
  controller:
    poles: [-0.5, -0.6]

simulation:
  t_end: 20
  dt_output: 0.05
