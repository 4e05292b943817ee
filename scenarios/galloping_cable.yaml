# An oscillator driven through a galloping cable: a string with physical Kelvin–Voigt damping
# β z_xxt and a negative viscous damping d < 0 (wind-induced galloping), damped_wave plugin.
#
#   plant     ẇ = E w + F z_x(0,t),  E = [[0, 1], [-1, 0]] (poles ±i), F = [0, 1]ᵀ, y = w1
#   actuator  z_tt = z_xx + β z_xxt − d z_t on (0, 1), β = 0.02, d = −0.6; z(0) = 0 (the ODE end
#             is fixed and feels the cable's slope), force input z_x(1) + β z_xt(1) = u
#             G(s) = 1/((1 + βs) cosh(μ)), μ² = (s² + d s)/(1 + βs)
#
# A mode sin(κx), κ = (n + ½)π, has λ² + (d + βκ²) λ + κ² = 0: unstable exactly while
# d + βκ² < 0, i.e. for the two lowest modes, as the complex pairs 0.27533 ± 1.54648i and
# 0.07793 ± 4.71174i; the stable part's abscissa is −0.31685 (n = 2). pdeode moves the two pairs
# into the ODE in real form (docs/pipeline.md), giving a 6-state plant, and designs Theorem 3.7's
# output feedback on it.
# What you should see (`pdeode run scenarios/galloping_cable.yaml`): the design moves 4 PDE
# modes (two pairs); the verification finds every placed pole (worst relative distance 3.4e-4 at
# N = 200, 1.4e-3 at N = 100: second order) and the loop's spectral abscissa at the stable
# part's −0.3172, the cable's third mode, which the design leaves alone and the initial state
# barely excites (the trajectory fit reads 0.586); |w| falls from 1.41 to 4.5e-4 by t = 20.
name: galloping_cable
description: "Oscillator through a galloping cable (Kelvin-Voigt string with negative damping): two complex unstable pairs moved into the ODE"

plant:
  E: [[0, 1], [-1, 0]]
  F: [0, 1]          # the cable's slope z_x(0) drives w2
  G: [[1, 0]]        # the measured output y = w1
  w0: [1, 1]

pde:
  plugin: damped_wave
  role: actuator
  resolution: 200
  parameters:
    length: 1
    speed: 1
    kelvin_voigt: 0.02     # β z_xxt, physical material damping
    damping: -0.6          # −d z_t with d < 0: the aerodynamic negative damping
    left_boundary: fixed   # z(0) = 0
    input: neumann         # z_x(1) + β z_xt(1) = u (the force at the far end)
    output: slope          # the plant sees z_x(0)

design:
  method: sylvester
  type: output
  # Each open-loop pair moved left, its frequency kept: a placement the weakly actuated
  # 4.7 rad/s mode can follow with moderate gains (six real poles clustered in [-1.6, -0.6]
  # need a badly conditioned K, whose O(h²) design error then moves the poles by O(0.1)).
  controller:
    poles: [[-0.6, 1], [-0.6, -1], [-0.8, 1.5], [-0.8, -1.5], [-0.6, 4.7], [-0.6, -4.7]]
  observer:
    poles: [[-0.7, 1], [-0.7, -1], [-0.9, 1.5], [-0.9, -1.5], [-0.7, 4.7], [-0.7, -4.7]]

simulation:
  t_end: 20
  dt_output: 0.05
