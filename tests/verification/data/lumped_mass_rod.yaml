# Example 5.1's oscillator driven through a heat rod with a lumped thermal mass at x = 0
# (test plugin lumped_mass_rod): the rod's eigenvalue 0 is moved into the ODE with the plugin's
# input coupling <B, psi> = 1/(l + m); with pde.parameters.wrong_coupling = true the plugin
# reports 1/l instead, and the designed loop misses its poles: decay 0.267 instead of 0.5
# (state feedback in tests/verification/lumped_mass_rod_reference.py; output feedback has the
# same rightmost eigenvalue by the separation of controller and observer poles).
name: lumped_mass_rod
plant:
  E: [[0, 1], [-1, 0]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [1, 1]
pde:
  plugin: lumped_mass_rod
  role: actuator
  resolution: 200
  parameters:
    length: 1
    mass: 0.5
    wrong_coupling: false
design:
  method: sylvester
  type: output
  controller:
    poles: [-0.5, -1, -1.5]
  observer:
    poles: [-0.5, -1, -1.5]
simulation:
  t_end: 20
  dt_output: 0.1
