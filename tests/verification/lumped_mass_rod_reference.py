#!/usr/bin/python3
"""Independent reference for the test plugin lumped_mass_rod (tests/verification).

Heat rod z_t = z_xx on (0, l), lumped mass m z_t(0) = z_x(0), flux input z_x(l) = u, y = z(0):
    G(s) = 1 / (sqrt(s) sinh(sqrt(s) l) + m s cosh(sqrt(s) l)).
Prints
  (a) the first eigenvalues: 0 and -mu_k^2, tan(mu l) = -m mu;
  (b) the residue of G at 0 (= 1/(l + m));
  (c) the finite-difference matrices at N = 200 (built here in numpy) and their eigenvalues
      against (a);
  (d) the Example 5.1 oscillator w' = E w + F z(0) in cascade with the rod, state feedback
      u = K_w w + K_z z designed with the rod's zero mode moved into the ODE, with the correct
      input coupling 1/(l + m) and with the wrong one 1/l, and the closed-loop decay rates.

Standalone, needs numpy and scipy only (Debian: python3-numpy python3-scipy):
    python3 tests/verification/lumped_mass_rod_reference.py
"""
import numpy as np
import scipy.linalg as sla
import scipy.optimize as sopt
import scipy.signal as ssig

LENGTH = 1.0
MASS = 0.5
N = 200


def transfer(s, length=LENGTH, mass=MASS):
    w = np.sqrt(complex(s))
    return 1.0 / (w * np.sinh(w * length) + mass * s * np.cosh(w * length))


def exact_eigenvalues(count, length=LENGTH, mass=MASS):
    """0 and -mu_k^2, mu_k the root of sin(mu l) + m mu cos(mu l) in ((k - 1/2) pi/l, k pi/l)."""
    f = lambda mu: np.sin(mu * length) + mass * mu * np.cos(mu * length)
    values = [0.0]
    k = 1
    while len(values) < count:
        mu = sopt.brentq(f, (k - 0.5) * np.pi / length, k * np.pi / length, xtol=1e-15, rtol=1e-15)
        values.append(-mu * mu)
        k += 1
    return np.array(values)


def discrete_rod(n_cells, length=LENGTH, mass=MASS):
    """A_h, B_h, C_h, W on the nodes x_i = i h, i = 0..N (all states)."""
    h = length / n_cells
    n = n_cells + 1
    a = np.zeros((n, n))
    w0 = mass + h / 2
    a[0, 0], a[0, 1] = -1 / (h * w0), 1 / (h * w0)
    for i in range(1, n_cells):
        a[i, i - 1], a[i, i], a[i, i + 1] = 1 / h**2, -2 / h**2, 1 / h**2
    a[n_cells, n_cells - 1], a[n_cells, n_cells] = 2 / h**2, -2 / h**2
    b = np.zeros((n, 1))
    b[n_cells, 0] = 2 / h
    c = np.zeros((1, n))
    c[0, 0] = 1.0
    weights = np.full(n, h)
    weights[0], weights[-1] = w0, h / 2
    return a, b, c, np.diag(weights)


def zero_mode(a, c):
    """Right/left eigenvectors V, U of the eigenvalue of A_h nearest 0, C V = 1, U^T V = 1."""
    vals, right = np.linalg.eig(a)
    k = np.argmin(np.abs(vals))
    v = np.real(right[:, [k]])
    v = v / (c @ v)[0, 0]
    vals_t, left = np.linalg.eig(a.T)
    k = np.argmin(np.abs(vals_t))
    u = np.real(left[:, [k]])
    u = u / (u.T @ v)[0, 0]
    return v, u, vals[np.argmin(np.abs(vals))]


def main():
    np.set_printoptions(precision=10, linewidth=120)
    l, m = LENGTH, MASS
    print(f"lumped_mass_rod reference: length = {l}, mass = {m}")

    # (a)
    exact = exact_eigenvalues(6)
    mus = np.sqrt(-exact[1:])
    print("\n(a) eigenvalues: 0 and -mu_k^2, tan(mu l) = -m mu")
    for k, mu in enumerate(mus, start=1):
        print(f"    mu_{k} = {mu:.12f}   lambda_{k} = {-mu * mu:.12f}   "
              f"tan(mu l) + m mu = {np.tan(mu * l) + m * mu:.1e}")
    print(f"    stable_part_abscissa = -mu_1^2 = {exact[1]:.12f}")

    # (b) residue at 0: contour integral on |s| = r (next pole at -mu_1^2), and s G(s) at small s
    r = 1.0
    theta = np.linspace(0, 2 * np.pi, 4097)[:-1]
    s_circle = r * np.exp(1j * theta)
    residue = np.mean([transfer(s) * s for s in s_circle])  # (1/2 pi i) \oint G ds
    print("\n(b) residue of G at 0")
    print(f"    contour |s| = {r}: {residue.real:.14f} (imag {residue.imag:.1e})")
    print(f"    s G(s) at s = 1e-8: {(1e-8 * transfer(1e-8)).real:.14f}")
    print(f"    1/(l + m)         : {1 / (l + m):.14f}")

    # (c)
    a_h, b_h, c_h, gram = discrete_rod(N)
    print(f"\n(c) finite differences at N = {N} ({N + 1} states)")
    print(f"    W A_h symmetric: max |W A - (W A)^T| = {np.abs(gram @ a_h - (gram @ a_h).T).max():.1e}")
    print(f"    A_h 1 = 0: max |A_h 1| = {np.abs(a_h @ np.ones(N + 1)).max():.1e}")
    disc = np.sort(np.linalg.eigvals(a_h).real)[::-1][:6]
    print("    k   exact                discrete             |error|")
    for k in range(6):
        print(f"    {k}   {exact[k]: .12f}   {disc[k]: .12f}   {abs(disc[k] - exact[k]):.3e}")
    for s in (1j, 1.0, 2 + 1j):
        g_h = (c_h @ np.linalg.solve(s * np.eye(N + 1) - a_h, b_h))[0, 0]
        print(f"    G_h({s}) = {g_h:.10f}, G = {transfer(s):.10f}, |diff| = {abs(g_h - transfer(s)):.2e}")

    # (d) Example 5.1 oscillator with state feedback
    e = np.array([[0.0, 1.0], [-1.0, 0.0]])
    f = np.array([[0.0], [1.0]])
    v, u, lam0 = zero_mode(a_h, c_h)
    n = N + 1
    proj = np.eye(n) - v @ u.T
    print(f"\n(d) Example 5.1 cascade, state feedback, N = {N}")
    print(f"    discrete zero eigenvalue {lam0:.1e}; U^T B_h = {(u.T @ b_h)[0, 0]:.14f} "
          f"(exact 1/(l+m) = {1 / (l + m):.14f})")
    # the stable part: orthonormal basis S of null(U^T) (A_h-invariant), A_s = S^T A_h S
    basis = sla.null_space(u.T)
    a_s = basis.T @ a_h @ basis
    e_a = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
    f_a = np.array([[0.0], [1.0], [0.0]])
    # E_a Pi_s - Pi_s A_s = F_a C_h S; Pi = Pi_s S^T P (zero on V)
    pi_s = sla.solve_sylvester(e_a, -a_s, f_a @ c_h @ basis)
    pi = pi_s @ basis.T @ proj
    residual = np.abs(e_a @ pi - pi @ a_h - f_a @ c_h @ proj).max()
    pi_b1 = pi @ b_h
    print(f"    Sylvester residual {residual:.1e}; Pi B_h = {pi_b1.ravel()}")
    poles = np.array([-0.5, -1.0, -1.5])
    results = {}
    for label, coupling in (("correct 1/(l+m)", 1 / (l + m)), ("wrong 1/l", 1 / l)):
        j_a = np.array([[0.0], [0.0], [coupling]])
        placed = ssig.place_poles(e_a, pi_b1 + j_a, poles)
        k = -placed.gain_matrix  # sigma(E_a + (Pi B1 + J_a) K) = poles
        design = np.sort_complex(np.linalg.eigvals(e_a + (pi_b1 + j_a) @ k))
        k_w = k[:, :2]
        k_z = k[:, [2]] @ u.T + k @ pi
        closed = np.block([[e, f @ c_h], [b_h @ k_w, a_h + b_h @ k_z]])
        ev = np.linalg.eigvals(closed)
        ev = ev[np.argsort(-ev.real)]
        results[label] = -ev[0].real
        print(f"\n    {label}: c = {coupling:.6f}")
        print(f"      K = {k.ravel()}  (design spectrum {np.round(design.real, 10)})")
        print("      rightmost closed-loop eigenvalues:")
        shown = 0
        for lam in ev:
            if shown >= 5:
                break
            if lam.imag < -1e-12:
                continue
            print(f"        {lam.real: .10f} {'+-' if abs(lam.imag) > 1e-12 else '  '} "
                  f"{abs(lam.imag):.10f}i")
            shown += 1
        print(f"      decay rate -max Re = {-ev[0].real:.10f}")
    print("\n    summary: decay rate correct = {:.6f}, wrong = {:.6f}".format(
        results["correct 1/(l+m)"], results["wrong 1/l"]))


if __name__ == "__main__":
    main()
