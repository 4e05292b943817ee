# Test data: the state-feedback (Theorem 3.4) variant of scenarios/regulation_ex51.yaml, checked
# against tests/regulation/regulation_modal_reference.py.
#
# Output regulation through a PDE actuator: Example 5.1's oscillator (driven through the
# Neumann–Neumann heat rod) made to track r(t) = 1 + sin(0.5 t) while a constant load of 0.2 is
# added to the rod's input from t = 5 on (docs/regulation.md).
#
#   plant     ẇ = E w + F z(0,t),  E = [[0, 1], [-1, 0]], F = [0, 1]ᵀ, y = w1
#   actuator  z_t = z_xx on (0, 1), z_x(0) = 0, z_x(1) = u + d(t)
#   regulated e = y − r
#
# The internal model holds the exosystem's frequencies 0 (the constant part of r and the load)
# and 0.5 (the sinusoid): η' = G1 η + G2 e with three states. pdeode appends it to the plant, moves
# the rod's eigenvalue 0 into the ODE as in Example 5.1, and designs Theorem 3.7's output-feedback
# controller for the six-state augmented ODE [w; η; ζ]. The verification checks the placed
# eigenvalues and that the transfer from (d, r) to e vanishes at s = 0 and s = 0.5 i.
name: regulation_ex51_state
description: "Example 5.1's oscillator tracking 1 + sin(0.5 t) against a constant load, through a heat rod"

plant:
  E: [[0, 1], [-1, 0]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [1, 1]

pde:
  plugin: diffusion
  role: actuator
  resolution: 400
  parameters:
    length: 1
    a: 1
    input_type: flux
    free_end_bc: neumann
    output_type: value

regulation:
  frequencies: [0, 0.5]
  reference: ["1 + sin(0.5*t)"]

design:
  method: sylvester
  type: state
  controller:
    poles: [-0.5, -0.75, -1, -1.25, -1.5, -1.75]

simulation:
  t_end: 20
  dt_output: 0.5
  rtol: 1.0e-10
  atol: 1.0e-12
  disturbance: ["(t > 5) ? 0.2 : 0"]
