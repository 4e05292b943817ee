"""Modal numpy/scipy reference: output regulation of an oscillator driven through a heat rod.

Plant:  w' = E w + F y_rod,  E = [[0, 1], [-1, 0]],  F = [0, 1]^T,  y = w1,  w(0) = [1, 1].
Rod:    z_t = z_xx on (0,1),  z_x(0,t) = 0,  z_x(1,t) = u(t),  y_rod = z(0,t),  z(x,0) = 0.
Modes:  phi_0 = 1, phi_k = sqrt(2) cos(k pi x);  lambda_0 = 0, lambda_k = -(k pi)^2;
        zeta_k' = lambda_k zeta_k + b_k u,  b_0 = 1, b_k = sqrt(2) (-1)^k;
        y_rod = sum_k c_k zeta_k,  c_0 = 1, c_k = sqrt(2);
        transfer  sum_k c_k b_k / (s - lambda_k) = 1 / (sqrt(s) sinh(sqrt(s)))  (checked below).
Exosignals: r(t) = 1 + sin(0.5 t);  d(t) = 0.2 for t > 5, else 0;  u = u_law + d;  e = w1 - r.
Internal model: eta' = G1 eta + G2 e,  G1 = blockdiag([0], [[0, 0.5], [-0.5, 0]]),
        G2 = [1, 0, 1]^T,  eta(0) = 0.
Augmented ODE state X = [w1, w2, eta1, eta2, eta3, zeta_0] (mode 0 is not stable):
        X' = E_X X + F_X sum_{k>=1} c_k zeta_k + B_X u + [0, 0, -G2 r, 0],
        E_X = [[E, 0, F c_0], [G2 [1 0], G1, 0], [0, 0, 0]],  F_X = [F; 0; 0],  B_X = b_0 e_6.
Sylvester design:  Pi_k = (E_X - lambda_k I)^{-1} F_X c_k  (k >= 1, so E_X Pi - Pi A_s = F_X C_s),
        PiB = sum_{k>=1} Pi_k b_k = h(E_X) F_X  with  h(s) = 1/(sqrt(s) sinh(sqrt(s))) - 1/s,
        u_law = K (X + sum_{k>=1} Pi_k zeta_k),
        sigma(E_X + (B_X + PiB) K) = {-0.5, -0.75, -1, -1.25, -1.5, -1.75}.
With Xt = X + sum_k Pi_k zeta_k one gets Xt' = E_X Xt + (B_X + PiB) u + exo, so the closed-loop
spectrum is {placed poles} U {lambda_k, k >= 1} and e decays like exp(-0.5 t).
The closed loop is integrated with M modes in the coordinates (Xt, zeta_1..zeta_M), where the
Jacobian is sparse; the right-hand side is the physical model above evaluated at X = Xt - P zeta.
K uses the exact PiB; the M-mode loop uses the truncated sums, so results converge like 1/M^2.
Integration restarts at every output time (multiples of 0.5, incl. the step of d at t = 5), so no
output is interpolated; at t = 5 itself d = 0.  JSON results are those of the 2M-mode run.
"""
import json
import sys

import numpy as np
import scipy.sparse as sp
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar
from scipy.signal import place_poles

E = np.array([[0.0, 1.0], [-1.0, 0.0]])
F = np.array([0.0, 1.0])
G1 = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.5], [0.0, -0.5, 0.0]])
G2 = np.array([1.0, 0.0, 1.0])
POLES = np.array([-0.5, -0.75, -1.0, -1.25, -1.5, -1.75])
T_OUT = np.linspace(0.0, 20.0, 41)

EX = np.zeros((6, 6))
EX[0:2, 0:2] = E
EX[0:2, 5] = F * 1.0                      # rod mode 0 (c_0 = 1) drives w2
EX[2:5, 0] = G2                           # y = w1 drives eta
EX[2:5, 2:5] = G1
FX = np.array([0.0, 1.0, 0, 0, 0, 0])
BX = np.array([0.0, 0, 0, 0, 0, 1.0])    # b_0 = 1


def r(t):
    return 1.0 + np.sin(0.5 * t)


def g(s):
    q = np.sqrt(s + 0j)
    return 1.0 / (q * np.sinh(q))


def modes(n):
    k = np.arange(1, n + 1)
    return -(k * np.pi) ** 2, np.sqrt(2.0) * (-1.0) ** k, np.sqrt(2.0) * np.ones(n)


def check_transfer(n=200000):
    """Alternating series: tail after n terms is bounded by the first omitted term."""
    lam, b, c = modes(n + 1)
    for s in (0.7, 2 + 3j):
        terms = c * b / (s - lam)
        partial = 1.0 / s + terms[:n].sum()
        err = abs(partial - g(s))
        assert err <= abs(terms[n]) + 1e-13 * abs(g(s)), (s, err)
        print(f"transfer check s={s}: |sum - g| = {err:.2e} <= tail bound {abs(terms[n]):.2e}",
              file=sys.stderr)


def pib_design(n=20000):
    """PiB = h(E_X) F_X by a trapezoidal Cauchy integral on |s| = 3 (encloses sigma(E_X), excludes
    lambda_k, k >= 1): exponentially convergent.  Cross-checked against the mode sum."""
    npts, rad = 256, 3.0
    s = rad * np.exp(2j * np.pi * (np.arange(npts) + 0.5) / npts)
    h = g(s) - 1.0 / s
    res = np.linalg.solve(s[:, None, None] * np.eye(6) - EX, np.broadcast_to(FX, (npts, 6))[..., None])
    pib = np.real(np.mean((h * s)[:, None] * res[..., 0], axis=0))
    lam, b, c = modes(n + 1)
    pik = np.linalg.solve(EX[None] - lam[:, None, None] * np.eye(6), (c[:, None] * FX)[..., None])[..., 0]
    terms = pik * b[:, None]
    sums = np.cumsum(terms, axis=0)
    avg = 0.5 * (sums[n - 2] + sums[n - 1])   # averaged partial sums of an alternating series
    err = np.max(np.abs(avg - pib))
    assert err <= np.max(np.abs(terms[n])), err
    print(f"PiB: contour vs {n}-mode sum {err:.2e} (first omitted term {np.max(np.abs(terms[n])):.2e})",
          file=sys.stderr)
    return pib


def design():
    pib = pib_design()
    B = (BX + pib)[:, None]
    K = -place_poles(EX, B, POLES).gain_matrix[0]
    eig = np.sort(np.linalg.eigvals(EX + B @ K[None, :]).real)
    assert np.max(np.abs(eig - np.sort(POLES))) < 1e-9
    assert np.max(np.abs(np.linalg.eigvals(EX + B @ K[None, :]).imag)) < 1e-9
    return pib, K


def simulate(M, K):
    lam, b, c = modes(M)
    P = np.linalg.solve(EX[None] - lam[:, None, None] * np.eye(6), (c[:, None] * FX)[..., None])[..., 0].T
    S = EX @ P - P * lam[None, :] - np.outer(FX, c)           # Sylvester residual, ~ rounding
    assert np.max(np.abs(S)) < 1e-13
    pibM = P @ b
    # exact Jacobian in (Xt, zeta): [[E_X + (B_X + P b) K, P A_s - E_X P + F_X C_s], [b K, A_s]]
    J = sp.bmat([[sp.csr_matrix(EX + np.outer(BX + pibM, K)), sp.csr_matrix(-S)],
                 [sp.csr_matrix(np.outer(b, K)), sp.diags(lam)]], format="csc")

    def rhs(t, y, dval):
        Xt, z = y[:6], y[6:]
        X = Xt - P @ z
        u = K @ Xt + dval                  # = K (X + P zeta) + d
        Xd = EX @ X + FX * (c @ z) + BX * u
        Xd[2:5] -= G2 * r(t)
        zd = lam * z + b * u
        return np.concatenate([Xd + P @ zd, zd])

    y = np.zeros(6 + M)
    y[0:2] = [1.0, 1.0]
    out = [y.copy()]
    for t0, t1 in zip(T_OUT[:-1], T_OUT[1:]):   # chunk ends are output times; t = 5 is a chunk end
        dval = 0.2 if t0 >= 5.0 else 0.0
        sol = solve_ivp(rhs, (t0, t1), y, method="Radau", jac=J, rtol=1e-11, atol=1e-13, args=(dval,))
        assert sol.success, sol.message
        y = sol.y[:, -1]
        out.append(y.copy())
    Y = np.array(out)
    X = Y[:, :6] - Y[:, 6:] @ P.T
    d = np.where(T_OUT > 5.0, 0.2, 0.0)
    return {"e": X[:, 0] - r(T_OUT), "u": Y[:, :6] @ K + d, "eta": X[:, 2:5]}


def main():
    check_transfer()
    pib, K = design()
    print("PiB =", np.array2string(pib, precision=12), file=sys.stderr)
    print("K   =", np.array2string(K, precision=12), file=sys.stderr)
    M = 6000
    res, res2 = simulate(M, K), simulate(2 * M, K)
    conv = float(np.max(np.abs(res["e"] - res2["e"])))   # truncation error ~ 1/M^2
    e = res2["e"]
    sel = T_OUT >= 10.0
    tt, ee = T_OUT[sel], e[sel]
    naive = -np.polyfit(tt, np.log(np.abs(ee)), 1)[0]
    # For t >= 10 the rod modes (exp(-pi^2 t)) are extinct and e is a sum of exp(p_i t), p_i the
    # placed poles; fit the slowest rate a with the five faster poles as the other basis functions.
    def fit(a):
        basis = np.exp(-np.outer(tt - 10.0, np.concatenate([[a], -POLES[1:]])))
        coef, *_ = np.linalg.lstsq(basis, ee, rcond=None)
        return np.linalg.norm(basis @ coef - ee), coef
    rate = minimize_scalar(lambda a: fit(a)[0], bounds=(0.3, 0.7), method="bounded",
                           options={"xatol": 1e-10}).x
    resid, coef = fit(rate)
    print(json.dumps({"t": T_OUT.tolist(), "e": e.tolist(), "u": res2["u"].tolist(),
                      "eta": res2["eta"].tolist(), "PiB": pib.tolist(), "K": K.tolist(),
                      "modes": 2 * M, "convergence": conv}))
    print(f"modes={2 * M} max|e_{M}-e_{2 * M}|={conv:.2e} |e(20)|={abs(e[-1]):.3e} "
          f"log|e| slope fit on [10,20]={naive:.4f} (biased by faster poles) "
          f"multi-exponential fitted rate={rate:.8f} (expected 0.5, residual {resid:.1e}, "
          f"slowest coefficient {coef[0]:.4g})", file=sys.stderr)

if __name__ == "__main__":
    main()
