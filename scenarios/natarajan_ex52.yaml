# The paper's Example 5.2: an oscillator observed through a string (damped-wave sensor).
#
#   plant   ẇ = E w + F u,  E = [[0, 1], [-1, 0]], F = [0, 1]ᵀ, u = sin 5t
#   sensor  z_tt = z_xx on (0, 1), z_x(0) = z_t(0) (absorbing end), z(1) = Ḡ w, Ḡ = [1, 0],
#           measured y = z(0)                                     G(s) = e^{-s}
#
# pdeode works in the direct Dirichlet form (no lifting is needed): C1Π = Ḡ e^{-E} = [cos 1, -sin 1]
# and the observer gain for σ(E1 + L C1Π) = {-1, -2} is L = [-2.462378, 1.984111]ᵀ.
name: natarajan_ex52
description: "Natarajan, Example 5.2: oscillator with an absorbing-end string sensor, observer"

plant:
  E: [[0, 1], [-1, 0]]
  F: [0, 1]
  G: [[1, 0]]        # Ḡ: the plant output that drives the string's end z(1)
  w0: [-1, 2]

pde:
  plugin: damped_wave
  role: sensor
  resolution: 200
  parameters:
    length: 1
    speed: 1
    left_boundary: damped
    boundary_damping: 1   # z_x(0) = z_t(0)
    input: dirichlet      # z(1) = Ḡ w
    output: displacement  # y = z(0)

design:
  method: sylvester
  type: observer
  observer:
    poles: [-1, -2]

simulation:
  t_end: 15
  dt_output: 0.02
  rtol: 1.0e-8
  atol: 1.0e-10
  input: ["sin(5*t)"]     # u(t) = sin 5t drives the plant
