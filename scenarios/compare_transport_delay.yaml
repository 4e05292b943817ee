# Input delay as a transport PDE (Krstic & Smyshlyaev 2008): both design families side by side.
#
#   plant     ẇ = E w + F z(0,t),  E = [[0, 1], [-1, 0.2]] (unstable oscillation 0.1 ± 0.995i),
#             F = [0, 1]ᵀ, y = w1
#   actuator  z_t = z_x on (0, 1), z(1) = u: the plant receives u(t − 1), G(s) = e^{−s}
#
# What it shows. The Sylvester design (Theorem 3.4) and the predictor (docs/backstepping.md §1a) are the same
# law for a delay: with one input the poles fix K, and docs/backstepping.md §6 gives K_N = K e^{E D}. Both
# place σ(E + F K) = {-1, -1.5}.
# What a reader should see (`pdeode compare scenarios/compare_transport_delay.yaml`): the two
# columns agree to the discretisation error (second-order upwind, N = 200): the same decay rate
# (≈ 1), the same control effort and the same margin. The margin is along the transport speed
# (generator scale δ: A_h -> (1 + δ) A_h with B_h kept, i.e. the delay 1/(1 + δ) and the
# input gain 1/(1 + δ)): predictors tolerate a delay mismatch of a
# few ten per cent only. Replace the poles by `lqr:` weights to see the two families differ
# (LQR is then solved for different pairs, (E1, ΠB1) against (E1, F1)).
name: compare_transport_delay
description: "Unstable oscillator behind an input delay: Sylvester design vs predictor (backstepping)"

plant:
  E: [[0, 1], [-1, 0.2]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [1, 0]

pde:
  plugin: transport
  role: actuator
  resolution: 200
  parameters:
    length: 1
    speed: 1

design:
  method: sylvester         # pdeode compare runs each of compare.designs
  type: state
  controller:
    poles: [-1, -1.5]

simulation:
  t_end: 15
  dt_output: 0.02
  integrator: bdf

compare:
  designs: [sylvester, backstepping]
  margin:
    parameter: generator_scale   # A_h -> (1 + δ) A_h, B_h kept: delay and input gain 1/(1 + δ)
    max: 10
