#!/usr/bin/env python3
"""Independent reference for the multi-channel cascade scenarios/mimo_heat_two_port.yaml.

Example 5.1's oscillator behind the heat_two_port rod (z_t = z_xx on (0, 1), inputs z_x(0) = u1,
z_x(1) = u2, outputs z(0), z(1)). The rod's constant mode (eigenvalue 0, C phi = (1, 1),
<B, psi> = (-1, 1)) is moved into the ODE:
    E1 = [[E, F C phi], [0, 0]],  F1 = [F; 0],  J1 = [0; <B, psi>],
and the stable part is G_s(s) = G(s) - C phi <B, psi> / s. Pi B1 (3 x 2) is, for each eigenvalue
mu of E1 with left eigenvector v,  v^T Pi B1 = v^T F1 G_s(mu), i.e. with E1 = R diag(mu) R^-1,
    Pi B1 = R [ (R^-1 F1)_i G_s(mu_i) ]_i.
G is the closed form [[-cosh mu, 1], [-1, cosh mu]] / (mu sinh mu), mu^2 = s; G_s(0), where the
formula has the removed pole, is the mean of G_s on the circle |s| = 1/2 (G_s is analytic in
|s| < pi^2). Prints Pi B1 to 15 digits; tests/synthesis/mimo_cascade_test.cpp quotes them.

    python3 tests/synthesis/heat_two_port_reference.py
"""
import numpy as np


def transfer(s):
    mu = np.sqrt(complex(s))
    return np.array([[-np.cosh(mu), 1.0], [-1.0, np.cosh(mu)]]) / (mu * np.sinh(mu))


RESIDUE = np.outer([1.0, 1.0], [-1.0, 1.0])  # C phi <B, psi>


def stable_part(s):
    if abs(s) > 1e-3:
        return transfer(s) - RESIDUE / s
    points = 0.5 * np.exp(2j * np.pi * (np.arange(256) + 0.5) / 256)
    return sum(transfer(p) - RESIDUE / p for p in points) / len(points)


E = np.array([[0.0, 1.0], [-1.0, 0.0]])
F = np.eye(2)
E1 = np.zeros((3, 3))
E1[:2, :2] = E
E1[:2, 2] = F @ np.array([1.0, 1.0])
F1 = np.vstack([F, np.zeros((1, 2))])
mus, R = np.linalg.eig(E1)
left = np.linalg.inv(R) @ F1  # rows (R^-1 F1)_i
rows = np.array([left[i] @ stable_part(mus[i]) for i in range(3)])
pib = (R @ rows)
assert np.max(np.abs(pib.imag)) < 1e-12
np.set_printoptions(precision=15)
print("G_s(0) =", stable_part(0.0).real.tolist())
print("Pi B1 =", pib.real.tolist())
