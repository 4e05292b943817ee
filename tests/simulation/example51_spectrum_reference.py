#!/usr/bin/env python3
"""Independent numpy/scipy reference for Example 5.1 (Natarajan, "Compensating
PDE actuator and sensor dynamics using Sylvester equations").

Plant: w' = E w + F z(0,t), y = G w; actuator: heat rod z_t = z_xx on (0,1),
z_x(0) = 0, z_x(1) = u, discretised with second-order finite differences on
all N+1 nodes (h = 1/N).  The rod's zero mode is moved into the ODE
(augmented plant E_a, F_a, J_a, G_a), the Sylvester equation
E_a Pi = Pi A_h + F_a C_h P, Pi V = 0 is solved on range(P), K and L are
placed at {-0.5, -1, -1.5}, and the closed-loop spectral abscissa of the
Theorem 3.7 controller is reported for a perturbed rod generator
(1 + delta) A_h.

Standalone: `python3 tests/simulation/example51_spectrum_reference.py`.
No C++ code is used.
"""

import os
import sys

try:
    import numpy as np
    import scipy.linalg as sla
    from scipy.signal import place_poles
except ImportError:  # e.g. a pyenv python without numpy: fall back to Debian's
    if os.path.exists("/usr/bin/python3") and os.path.realpath(
            sys.executable) != os.path.realpath("/usr/bin/python3"):
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    raise

N = 200
POLES = np.array([-0.5, -1.0, -1.5])
DELTAS = [0.0, -0.9, -0.942, -0.95, -0.99, 0.5, 10.0]


def rod(n):
    """Finite-difference Neumann heat rod: A_h, B_h (column), C_h (row)."""
    h = 1.0 / n
    A = np.zeros((n + 1, n + 1))
    A[0, 0], A[0, 1] = -2.0, 2.0
    for i in range(1, n):
        A[i, i - 1], A[i, i], A[i, i + 1] = 1.0, -2.0, 1.0
    A[n, n - 1], A[n, n] = 2.0, -2.0
    A /= h * h
    B = np.zeros((n + 1, 1))
    B[n, 0] = 2.0 / h
    C = np.zeros((1, n + 1))
    C[0, 0] = 1.0
    return A, B, C


def design(n=N):
    A, B, C = rod(n)
    m = n + 1

    # Zero mode: right eigenvector V = ones (C V = 1), left eigenvector U
    # computed numerically as the null vector of A^T, scaled so U^T V = 1.
    V = np.ones((m, 1))
    assert np.max(np.abs(A @ V)) < 1e-9
    _, s, vh = np.linalg.svd(A.T)
    U = vh[-1].reshape(m, 1)
    U = U / (U.T @ V).item()
    assert np.max(np.abs(U.T @ A)) < 1e-6 * np.max(np.abs(A))
    assert abs((C @ V).item() - 1.0) < 1e-14
    P = np.eye(m) - V @ U.T

    # Orthonormal basis Q (m x n) of range(P) = {z : U^T z = 0}.
    Qfull, _ = np.linalg.qr(np.hstack([U, np.eye(m)[:, :n]]))
    Q = Qfull[:, 1:m]
    assert np.max(np.abs(U.T @ Q)) < 1e-12
    assert np.max(np.abs(P @ Q - Q)) < 1e-10

    Ea = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
    Fa = np.array([[0.0], [1.0], [0.0]])
    Ja = np.array([[0.0], [0.0], [1.0]])
    Ga = np.array([[1.0, 0.0, 0.0]])
    UB = (U.T @ B).item()  # exact <B, psi> = 1

    # Sylvester equation on range(P): A_h Q = Q A_Q (range(P) is A_h-invariant).
    AQ = Q.T @ A @ Q
    assert np.max(np.abs(A @ Q - Q @ AQ)) < 1e-8 * np.max(np.abs(A))
    # Ea X - X AQ = Fa C Q   (solve_sylvester solves a X + X b = q)
    X = sla.solve_sylvester(Ea, -AQ, Fa @ C @ Q)
    Pi = X @ Q.T @ P  # Pi V = 0 by construction
    res = Ea @ Pi - Pi @ A - Fa @ C @ P
    PiB = Pi @ B

    Bk = PiB + Ja
    K = -place_poles(Ea, Bk, POLES).gain_matrix          # eig(Ea + Bk K)
    L = -place_poles(Ea.T, Ga.T, POLES).gain_matrix.T    # eig(Ea + L Ga)

    return dict(A=A, B=B, C=C, U=U, V=V, P=P, Q=Q, Ea=Ea, Fa=Fa, Ja=Ja,
                Ga=Ga, Pi=Pi, PiB=PiB, K=K, L=L, UB=UB,
                syl_res=np.max(np.abs(res)), PiV=np.max(np.abs(Pi @ V)))


def closed_loop(d, delta, restrict=True):
    """Closed-loop matrix: plant [w (2); z (N+1)], controller [wt (3); zt].

    zt is eta in R^N with z~ = Q eta if restrict, else z~ in R^{N+1}."""
    A, B, C = d["A"], d["B"], d["C"]
    Ea, Fa, Ja, Ga = d["Ea"], d["Fa"], d["Ja"], d["Ga"]
    P, Q, Pi, K, L = d["P"], d["Q"], d["Pi"], d["K"], d["L"]
    m = A.shape[0]
    E = np.array([[0.0, 1.0], [-1.0, 0.0]])
    F = np.array([[0.0], [1.0]])
    G = np.array([[1.0, 0.0]])

    # basis for z~: S (m x k), z~ = S eta; coordinate map R (k x m), eta' = R z~'
    if restrict:
        S, R = Q, Q.T  # Q^T P(...) is exact since P(...) lies in range(Q)
    else:
        S, R = np.eye(m), np.eye(m)
    k = S.shape[1]

    # controller
    Aww = Ea + L @ Ga + Ja @ K
    Awz = (Fa @ C @ P + Ja @ K @ Pi) @ S
    Azw = R @ P @ B @ K
    Azz = R @ P @ (A + B @ K @ Pi) @ S
    Cw = K              # u = Cw wt + Cz eta
    Cz = K @ Pi @ S

    n_tot = 2 + m + 3 + k
    M = np.zeros((n_tot, n_tot))
    iw, iz, iwt, izt = 0, 2, 2 + m, 2 + m + 3
    # plant w
    M[iw:iz, iw:iz] = E
    M[iw:iz, iz:iwt] = F @ C
    # plant rod (perturbed generator), u from controller
    M[iz:iwt, iz:iwt] = (1.0 + delta) * A
    M[iz:iwt, iwt:izt] = B @ Cw
    M[iz:iwt, izt:] = B @ Cz
    # controller wt: ... - L y, y = G w
    M[iwt:izt, iw:iz] = -L @ G
    M[iwt:izt, iwt:izt] = Aww
    M[iwt:izt, izt:] = Awz
    # controller z~
    M[izt:, iwt:izt] = Azw
    M[izt:, izt:] = Azz
    return M


def rightmost(M, count):
    ev = np.linalg.eigvals(M)
    ev = ev[np.argsort(-ev.real)]
    return ev[:count]


def fmt(z):
    if abs(z.imag) < 1e-12 * max(1.0, abs(z.real)):
        return "%.6g" % z.real
    return "%.6g %s %.6gi" % (z.real, "+" if z.imag >= 0 else "-", abs(z.imag))


def main():
    np.set_printoptions(precision=7, suppress=False, linewidth=120)
    d = design(N)
    print("Example 5.1 reference (numpy %s, scipy %s), N = %d"
          % (np.__version__, __import__("scipy").__version__, N))
    print("U^T B_h            = %.12g  (expected 1)" % d["UB"])
    print("Sylvester residual = %.3e, |Pi V| = %.3e" % (d["syl_res"], d["PiV"]))
    print("Pi B_h = [%.7f, %.7f, %.7f]" % tuple(d["PiB"].ravel()))
    print("K      = [%.6f, %.6f, %.6f]" % tuple(d["K"].ravel()))
    print("L      = [%.6f, %.6f, %.6f]^T" % tuple(d["L"].ravel()))
    eK = np.sort(np.linalg.eigvals(d["Ea"] + (d["PiB"] + d["Ja"]) @ d["K"]).real)
    eL = np.sort(np.linalg.eigvals(d["Ea"] + d["L"] @ d["Ga"]).real)
    print("eig(E_a+(PiB+J_a)K) = %s" % ", ".join("%.6g" % x for x in eK))
    print("eig(E_a+L G_a)      = %s" % ", ".join("%.6g" % x for x in eL))
    print()
    print("Closed loop restricted to z~ in range(P) (%d states):"
          % closed_loop(d, 0.0).shape[0])
    for delta in DELTAS:
        M = closed_loop(d, delta, restrict=True)
        ev = rightmost(M, 8)
        print("  delta = %-7g  abscissa = %.6g" % (delta, ev[0].real))
        if delta == 0.0:
            print("    8 rightmost eigenvalues:")
            for z in ev:
                print("      " + fmt(z))
    print()
    Mu = closed_loop(d, 0.0, restrict=False)
    evu = rightmost(Mu, 4)
    print("Unrestricted z~ in R^{N+1} (%d states), delta = 0:" % Mu.shape[0])
    print("  abscissa = %.6g  (spurious zero-mode eigenvalue)" % evu[0].real)
    print("  4 rightmost: " + ", ".join(fmt(z) for z in evu))


if __name__ == "__main__":
    main()
