# The plate of RORPack's 2-D heat example: the unit square, insulated, heated through the lower
# half of the left edge (∂z/∂n = u on x = 0, y ∈ [0, 0.5]) and measured by the mean temperature
# of the right half of the bottom edge (y = 0, x ∈ [0.5, 1]); its only unstable eigenvalue is 0.
# Here it is the actuator of Example 5.1's oscillator, with state feedback (Theorem 3.4).
name: heat_plate_rorpack
description: "RORPack's heat-plate configuration as the actuator of an oscillator, state feedback"

plant:
  E: [[0, 1], [-1, 0]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [1, 1]

pde:
  plugin: heat_plate
  role: actuator
  resolution: 32
  parameters:
    length_x: 1
    length_y: 1
    input_edge: left
    input_from: 0
    input_to: 0.5
    output_edge: bottom
    output_from: 0.5
    output_to: 1

design:
  method: sylvester
  type: state
  controller:
    poles: [-0.5, -1, -1.5]

simulation:
  t_end: 20
  dt_output: 0.05
