# How much of the edge must the heater cover? heat_plate_ex51 with the input segment centred on
# the right edge and its length swept from a tenth of the edge to all of it.
#
#   pdeode batch scenarios/sweep_heat_plate_segment.yaml -j 2
#   pdeode report out/sweep_heat_plate_segment --x pde.parameters.input_from --y peak_input
#
# The design places the same poles for every segment, so the decay rate stays 0.5; what changes
# is the effort: ΠB1 + J1 scales with the segment's length, and a shorter heater needs a larger
# gain and peak input.
name: sweep_heat_plate_segment
description: "heat_plate_ex51 with the input segment's length swept (centred on the right edge)"

plant:
  E: [[0, 1], [-1, 0]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [1, 1]

pde:
  plugin: heat_plate
  role: actuator
  resolution: 20
  parameters:
    length_x: 1
    length_y: 0.5
    input_edge: right
    input_from: 0.25          # swept with input_to below: segments [f, 1 − f]
    input_to: 0.75
    output_edge: left

design:
  method: sylvester
  type: state
  controller:
    poles: [-0.5, -1, -1.5]

simulation:
  t_end: 20
  dt_output: 0.05

sweep:
  mode: zip
  values:
    pde.parameters.input_from: [0.45, 0.375, 0.25, 0.125, 0]
    pde.parameters.input_to: [0.55, 0.625, 0.75, 0.875, 1]
