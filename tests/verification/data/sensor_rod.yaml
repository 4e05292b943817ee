# Example 5.1's oscillator observed through a Neumann heat rod (diffusion sensor, flux input
# z_x(1) = G w, output y = z(0)): the rod's eigenvalue 0 is moved into the ODE, the observer of
# Theorem 4.4 (Remark 4.8 J terms) places sigma(E1 + L (C1Pi + J1)) = {-0.5, -1, -1.5}. The
# observer's copy of the rod carries the moved mode along V (docs/pipeline.md), so the error
# w - w_hat decays at 0.5.
name: sensor_rod
plant:
  E: [[0, 1], [-1, 0]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [1, 1]
pde:
  plugin: diffusion
  role: sensor
  resolution: 100
  parameters:
    input_type: flux
    free_end_bc: neumann
    output_type: value
design:
  method: sylvester
  type: observer
  observer:
    poles: [-0.5, -1, -1.5]
simulation:
  t_end: 20
  dt_output: 0.1
