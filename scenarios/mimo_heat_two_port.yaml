# A multi-channel cascade (m = q = 2): Example 5.1's oscillator driven through the heat_two_port
# rod, which is heated at both ends (flux inputs z_x(0) = u1, z_x(1) = u2) and whose two end
# temperatures drive the two ODE states. The rod's constant mode (eigenvalue 0) is moved into the
# ODE as in Example 5.1; Pi B is 3 x 2, the gain K is 2 x 3. Output feedback with the poles of
# Example 5.1; `--set design.controller={lqr: {Q: [[1,0,0],[0,1,0],[0,0,1]], R: [[1,0],[0,1]]}}`
# gives the LQR gain instead.
name: mimo_heat_two_port
description: "Oscillator behind a heat rod with two flux inputs and two temperature outputs, output feedback"

plant:
  E: [[0, 1], [-1, 0]]
  F: [[1, 0], [0, 1]]   # n x q: z(0) drives w1, z(1) drives w2
  G: [[1, 0]]           # the measured output y = w1
  w0: [1, 1]

pde:
  plugin: heat_two_port
  role: actuator
  resolution: 200
  parameters:
    length: 1
    diffusivity: 1
    reaction: 0

design:
  method: sylvester
  type: output
  controller:
    poles: [-0.5, -1, -1.5]
  observer:
    poles: [-0.5, -1, -1.5]

simulation:
  t_end: 20
  dt_output: 0.05
  rtol: 1.0e-8
  atol: 1.0e-10
