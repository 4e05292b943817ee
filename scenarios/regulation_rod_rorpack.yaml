# Output regulation of a PDE alone with a boundary disturbance: RORPack's heat_1d_3 problem.
# A rod with diffusivity a(x) = 1 + 0.5 cos(5 pi x / 2), insulated at x = 0 and held at z = 0 at
# x = 1, is heated on [0.3, 0.4] and [0.6, 0.7] and measured by its mean temperatures on
# [0.1, 0.2] and [0.8, 0.9]; the heat flux -z_x(0) = 6 cos t enters at x = 0, where the controller
# does not act. The averages track r(t) = (2, 2 cos 3t + sin 2t) from the initial profile
# 0.5 (1 + cos(pi (1 - x))) (docs/regulation.md).
#
#   PDE        z_t = (a z_x)_x + b1 u1 + b2 u2,  z_x(0) = d(t) (input 3, not driven), z(1) = 0
#   outputs    y_i = the mean of z on [0.1, 0.2] and [0.8, 0.9]
#   regulated  e = y - r; internal model of the frequencies 0, 1, 2, 3, 6 (18 states)
name: regulation_rod_rorpack
description: "RORPack's heat_1d_3 rod: two distributed inputs track (2, 2 cos 3t + sin 2t) against a boundary flux 6 cos t"

pde:
  plugin: heat_rod
  role: actuator
  resolution: 100
  parameters:
    a: "1+0.5*cos(5*_pi*x/2)"
    flux_input: left         # input 3: z_x(0) = u3, the disturbance's way in

regulation:
  frequencies: [0, 1, 2, 3, 6]
  reference: ["2", "2*cos(3*t)+sin(2*t)"]
  pde_disturbance:
    inputs: [3]
    signals: ["-6*cos(t)"]   # z_x(0) = -6 cos t: the heat flux -a(0) z_x(0) = 6 a(0) cos t flows in

# The rod is stable (abscissa -2.47); the ODE part is the internal model alone (18 states) with two
# inputs. Placed poles: the internal model's eigenvalues 0, ±i, ±2i, ±3i, ±6i (each twice, one per
# output) moved to real parts -2 and -2.1 for K (a decay rate above RORPack's 1.3 for this problem,
# below the rod's 2.47), to -4 and -4.2 for the observer of Theorem 3.7. LQR gains with identity
# weights reach only a rate of 0.15 to 0.5 here.
design:
  method: sylvester
  type: output
  controller:
    poles: [-2, -2.1, [-2, 1], [-2, -1], [-2.1, 1], [-2.1, -1], [-2, 2], [-2, -2], [-2.1, 2], [-2.1, -2],
            [-2, 3], [-2, -3], [-2.1, 3], [-2.1, -3], [-2, 6], [-2, -6], [-2.1, 6], [-2.1, -6]]
  observer:
    poles: [-4, -4.2, [-4, 1], [-4, -1], [-4.2, 1], [-4.2, -1], [-4, 2], [-4, -2], [-4.2, 2], [-4.2, -2],
            [-4, 3], [-4, -3], [-4.2, 3], [-4.2, -3], [-4, 6], [-4, -6], [-4.2, 6], [-4.2, -6]]

simulation:
  t_end: 8
  dt_output: 0.02
  initial_profiles:
    z: "0.5*(1+cos(_pi*(1-x)))"
