# Output regulation of a PDE alone: an insulated unit plate, heated through the half-edges
# {y = 0, x < 1/2} and {y = 1, x < 1/2}, measured by the mean temperatures of the same half-edges,
# made to track r(t) = (-1, cos(pi t)) from rest (docs/regulation.md). This is the 2-D heat problem
# of the peer RORPack (its example heat_2d_1), whose model is pre-stabilized by u = -y; here the
# plate is taken as it is: its eigenvalue 0 is moved into the ODE part, which is otherwise the
# internal model (frequencies 0 and pi, two regulated outputs: six states).
#
#   PDE        z_t = z_xx + z_yy on (0, 1)², dz/dn = 0 except dz/dn = u1 on the lower segment, u2 on the upper one
#   outputs    y_i = the mean of z on input segment i
#   regulated  e = y - r
name: regulation_plate_alone
description: "An insulated plate (no plant) tracking (-1, cos(pi t)) through two half-edge inputs"

pde:
  plugin: heat_plate
  role: actuator
  resolution: 100          # 101 x 101 nodes
  parameters:
    input_edge: bottom
    input_from: 0
    input_to: 0.5
    input2_edge: top
    input2_from: 0
    input2_to: 0.5
    output_edge: bottom
    output_from: 0
    output_to: 0.5
    output2_edge: top
    output2_from: 0
    output2_to: 0.5

regulation:
  frequencies: [0, 3.141592653589793]
  reference: ["-1", "cos(pi*t)"]

# Seven ODE states (the plate's mode 0 and the internal model) and two inputs: LQR gains, whose
# closed loop is well conditioned (placed poles for this pair move by 5 % between the exact design
# and the 100 x 100 grid). K: Q = 10 I, R = I, spectral abscissa -0.714; L: Q = I, R = I on the
# eight measurements [y; eta].
design:
  method: sylvester
  type: output
  controller:
    lqr:
      Q: [[10, 0, 0, 0, 0, 0, 0], [0, 10, 0, 0, 0, 0, 0], [0, 0, 10, 0, 0, 0, 0], [0, 0, 0, 10, 0, 0, 0], [0, 0, 0, 0, 10, 0, 0], [0, 0, 0, 0, 0, 10, 0], [0, 0, 0, 0, 0, 0, 10]]
      R: [[1, 0], [0, 1]]
  observer:
    lqr:
      Q: [[1, 0, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0, 0], [0, 0, 1, 0, 0, 0, 0], [0, 0, 0, 1, 0, 0, 0], [0, 0, 0, 0, 1, 0, 0], [0, 0, 0, 0, 0, 1, 0], [0, 0, 0, 0, 0, 0, 1]]
      R: [[1, 0, 0, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0, 0, 0], [0, 0, 1, 0, 0, 0, 0, 0], [0, 0, 0, 1, 0, 0, 0, 0], [0, 0, 0, 0, 1, 0, 0, 0], [0, 0, 0, 0, 0, 1, 0, 0], [0, 0, 0, 0, 0, 0, 1, 0], [0, 0, 0, 0, 0, 0, 0, 1]]

simulation:
  t_end: 16
  dt_output: 0.05

storage:
  profiles:
    every: 4
