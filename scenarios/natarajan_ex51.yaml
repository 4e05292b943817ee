# The paper's Example 5.1: an oscillator driven through a heat rod (diffusion actuator).
#
#   plant     ẇ = E w + F z(0,t),  E = [[0, 1], [-1, 0]] (poles ±i), F = [0, 1]ᵀ, y = w1
#   actuator  z_t = z_xx on (0, 1), z_x(0) = 0, z_x(1) = u      G(s) = 1/(√s sinh √s)
#
# The rod has the eigenvalue 0 (φ0 = 1); pdeode moves it into the ODE, giving the paper's
# E = [[0,1,0],[-1,0,1],[0,0,0]], F = [0,1,0]ᵀ, J = [0,0,1]ᵀ, G = [1,0,0]. The output-feedback
# controller Σ_c of Theorem 3.7 uses K with σ(E1 + (ΠB1 + J1)K) = {-0.5, -1, -1.5} and L with
# σ(E + LG) = {-0.5, -1, -1.5}.
# What you should see (`pdeode design`): ΠB1 = [0.0192366, -0.1646375, 0],
# K = [2.522576, -1.360868, -3.272576], L = [-3, -1.75, -0.75]ᵀ.
name: natarajan_ex51
description: "Natarajan, Example 5.1: oscillator with a Neumann-Neumann heat-rod actuator, output feedback"

plant:
  E: [[0, 1], [-1, 0]]
  F: [0, 1]          # n x q: the rod's output z(0) drives w2
  G: [[1, 0]]        # the measured output y = w1
  w0: [1, 1]

pde:
  plugin: diffusion
  role: actuator
  resolution: 200
  parameters:
    length: 1
    a: 1
    input_type: flux      # z_x(1) = u
    free_end_bc: neumann  # z_x(0) = 0
    output_type: value    # the plant sees z(0)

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
