# How much of the edge must the heater cover? An oscillator driven through an insulated plate,
# the heat flux entering through the right edge from its bottom corner up to a swept height, the
# plant seeing the mean temperature of the upper half of the left edge: from a tenth of the edge
# (the heater far from the sensed half) to all of it.
#
#   pdeode batch scenarios/sweep_heat_plate_segment.yaml -j 2
#   pdeode report out/sweep_heat_plate_segment --x pde.parameters.input_to --y peak_control
#
# What a reader should see: 5 complete runs with the same decay rate (0.499, the poles are the
# same) and an effort that grows as the heater shrinks: peak |u| 11.8 at a tenth of the edge,
# 1.18 for all of it, almost exactly 1/length (∫|u|² almost exactly 1/length²). At the
# oscillator's frequency the plate's modes across y (decay rates ≥ π²/L_y² ≈ 39) are fast, so
# what counts is the heat delivered, not where it enters: moving the heater away from the
# sensed half changes the effort by only 0.2 %.
name: sweep_heat_plate_segment
description: "Oscillator through an insulated plate: the input segment's length swept (from the right edge's bottom corner)"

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
    input_from: 0
    input_to: 0.5             # swept below
    output_edge: left
    output_from: 0.5          # the upper half of the left edge

design:
  method: sylvester
  type: state
  controller:
    poles: [-0.5, -1, -1.5]

simulation:
  t_end: 20
  dt_output: 0.05

sweep:
  values:
    pde.parameters.input_to: [0.1, 0.25, 0.5, 0.75, 1]
