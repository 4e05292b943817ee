#!/usr/bin/python3
"""Independent reference numbers for the damped_wave plugin's galloping cable.

    z_tt = c^2 z_xx + beta z_xxt - d z_t on (0, l),  z(0) = 0,
    c^2 z_x(l) + beta z_xt(l) = c^2 u,  y = z_x(0),
    c = 1, l = 1, beta = 0.02, d = -0.6.

Nothing here reuses the C++ formulas (entire functions of q, Evaluate()):
  - eigenvalues: numpy.roots of the modal quadratic lam^2 + (d + beta k^2) lam + c^2 k^2,
    k = (n + 1/2) pi / l;
  - G(s): shooting on the boundary-value problem in x of the Laplace-transformed PDE,
      (c^2 + beta s) z'' = (s^2 + d s) z,  z(0) = 0,  (c^2 + beta s) z'(l) = c^2,
    with scipy.integrate.solve_ivp (DOP853, complex values split into real/imag parts);
  - residues of G at the unstable eigenvalues: trapezoid rule for (1/2 pi i) ∮ G ds on a circle
    around the pole (exponentially convergent), G from the shooting above;
  - the stable part abscissa: max Re over the modes with Re < 0, n up to 2000, and -c^2/beta.

Run: /usr/bin/python3 tests/plugins/galloping_cable_reference.py
"""
import numpy as np
from scipy.integrate import solve_ivp

C, L, BETA, D = 1.0, 1.0, 0.02, -0.6


def kappa(n):
    return (n + 0.5) * np.pi / L


def mode_roots(n):
    k = kappa(n)
    return np.roots([1.0, D + BETA * k * k, C * C * k * k])


def transfer(s):
    """G(s) = z_x(0) for u = 1, by shooting from x = 0 with z(0) = 0, z'(0) = 1."""
    s = complex(s)
    ratio = (s * s + D * s) / (C * C + BETA * s)  # z'' = ratio z

    def rhs(_x, y):
        z = y[0] + 1j * y[1]
        w = y[2] + 1j * y[3]
        zz = ratio * z
        return [w.real, w.imag, zz.real, zz.imag]

    sol = solve_ivp(rhs, (0.0, L), [0.0, 0.0, 1.0, 0.0], method="DOP853", rtol=1e-13,
                    atol=1e-15)
    w_l = sol.y[2, -1] + 1j * sol.y[3, -1]
    # Linearity: the solution with z'(0) = a has z'(l) = a w_l; the force condition fixes a.
    return C * C / ((C * C + BETA * s) * w_l)


def residue(pole, radius=0.5, points=64):
    theta = 2.0 * np.pi * np.arange(points) / points
    circle = radius * np.exp(1j * theta)
    return np.mean([transfer(pole + z) * z for z in circle])


def main():
    print(f"c = {C}, l = {L}, beta = {BETA}, d = {D}; fixed end, Neumann force input, slope output")
    print("G(s) by shooting:")
    for s in [1.0, 0.5 + 3.0j, 1.0j, 2.0 + 0.5j, -0.3 + 2.0j]:
        g = transfer(s)
        # Accuracy of the shooting only: the closed form c^2/((c^2 + beta s) cosh(mu l)).
        mu = np.sqrt((s * s + D * s) / (C * C + BETA * s))
        closed = C * C / ((C * C + BETA * s) * np.cosh(mu * L))
        print(f"  s = {s!r:>12}: G = {g.real:.15e} {g.imag:+.15e}i"
              f"   (|G - closed form| = {abs(g - closed):.1e})")

    print("eigenvalues (numpy.roots), n = 0..3:")
    for n in range(4):
        for r in sorted(mode_roots(n), key=lambda z: -z.imag):
            print(f"  n = {n}: {r.real:.15e} {r.imag:+.15e}i")

    print("unstable pairs: residue of G at lambda (contour integral, r = 0.5, 64 points):")
    for n in range(2):
        lam = max(mode_roots(n), key=lambda z: z.imag)
        assert lam.real >= 0.0
        res = residue(lam)
        res_fine = residue(lam, radius=0.4, points=96)
        print(f"  n = {n}: lambda = {lam.real:.15e} {lam.imag:+.15e}i")
        print(f"         residue = {res.real:.15e} {res.imag:+.15e}i"
              f"   (|change with r = 0.4, 96 points| = {abs(res - res_fine):.1e})")

    stable = [r.real for n in range(2000) for r in mode_roots(n) if r.real < 0.0]
    unstable = sum(1 for n in range(2000) for r in mode_roots(n) if r.real >= 0.0)
    print(f"eigenvalues with Re >= 0 (n < 2000): {unstable}")
    print(f"stable part abscissa: max Re over stable modes = {max(stable):.15e}, "
          f"-c^2/beta = {-C * C / BETA:.15e}")


if __name__ == "__main__":
    main()
