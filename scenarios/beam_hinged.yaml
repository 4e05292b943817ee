# A hinged flexible arm driving an oscillator: Example 5.1's oscillator w'' = -w + y, its input y the
# displacement at mid-span of a Kelvin-Voigt beam pinned at its root and turned by a moment at its
# free tip (the beam plugin with root: pinned, input: moment). The arm's rigid rotation w ~ x is an
# eigenvalue at 0 (its partner at -d = -1); the design moves it into the ODE (n = 3) and places
# the three poles through the beam.
#
#   PDE   w_tt + w_t + (w + 0.01 w_t)_xxxx = 0 on (0, 1), w = w_xx = 0 at 0, tip moment u,
#         y = w(0.5)
#   ODE   w1' = w2, w2' = -w1 + y
#
# The rotation's eigenvectors are computed to about eps ||A_h|| / d (||A_h|| grows like N^4): at
# d = 1 the loop verifies at N = 100, 200 and 400 with its O(h^2) error; at d = 0.1 rounding
# overtakes that error near N = 200 (docs/writing-a-plugin.md).
name: beam_hinged
description: "Example 5.1's oscillator driven through a hinged Kelvin-Voigt arm (tip moment in, mid-span displacement out)"

plant:
  E: [[0, 1], [-1, 0]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [1, 1]

pde:
  plugin: beam
  role: actuator
  resolution: 100
  parameters:
    root: pinned
    input: moment
    sensor_position: 0.5
    stiffness: 1
    kelvin_voigt: 0.01
    damping: 1

design:
  method: sylvester
  type: state
  controller:
    poles: [-0.5, -0.6, -0.7]

simulation:
  t_end: 30
  dt_output: 0.05
