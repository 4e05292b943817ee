# A fluttering beam: negative viscous damping (d = -0.5, e.g. an aeroelastic load) makes the
# cantilever's first mode grow (lambda = 0.188 +- 3.511i). The pair is moved into the ODE part
# (in real form, docs/pipeline.md) and stabilized with the oscillator it drives.
#
#   PDE   w_tt - 0.5 w_t + (w + 0.01 w_t)_xxxx = 0 on (0, 1), clamped at 0, tip force u, y = w(1)
#   ODE   w1' = w2, w2' = -w1 + y
name: beam_flutter
description: "A fluttering Kelvin-Voigt cantilever (d < 0): its unstable pair moved into the ODE and stabilized"

plant:
  E: [[0, 1], [-1, 0]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [1, 0]

pde:
  plugin: beam
  role: actuator
  resolution: 100
  parameters:
    stiffness: 1
    kelvin_voigt: 0.01
    damping: -0.5

design:
  method: sylvester
  type: state
  controller:
    poles: [-0.5, -0.6, [-0.7, 3], [-0.7, -3]]

simulation:
  t_end: 20
  dt_output: 0.05
