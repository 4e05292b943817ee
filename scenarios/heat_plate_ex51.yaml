# Example 5.1's oscillator driven through a heat plate instead of the rod (docs/heat-plate.md).
#
#   plant     ẇ = E w + F y_plate,  E = [[0, 1], [-1, 0]] (poles ±i), F = [0, 1]ᵀ, y = w1
#   actuator  z_t = Δz on (0, 1) × (0, 0.5), every edge insulated (∂z/∂n = 0), the heat flux
#             ∂z/∂n = u enters through the middle half of the right edge (y ∈ [0.125, 0.375]);
#             the plant sees the mean temperature of the left edge.
#
# The plate's constant mode (eigenvalue 0) is moved into the ODE as the rod's is in Example 5.1
# (φ = 1, ψ = 1/(L_x L_y), so J = [0, 0, a |Γ_in| / (L_x L_y)] = [0, 0, 0.5]); the output-
# feedback controller of Theorem 3.7 places σ(E1 + (ΠB1 + J1)K) and σ(E + LG) at the paper's
# {-0.5, -1, -1.5}. `pdeode run` verifies the discrete closed loop's spectral abscissa −0.5.
name: heat_plate_ex51
description: "Example 5.1's oscillator through an insulated heat plate, flux input on part of one edge, output feedback"

plant:
  E: [[0, 1], [-1, 0]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [1, 1]

pde:
  plugin: heat_plate
  role: actuator
  resolution: 40            # 41 x 21 nodes
  parameters:
    length_x: 1
    length_y: 0.5
    input_edge: right
    input_from: 0.25
    input_to: 0.75
    output_edge: left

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
