#!/usr/bin/env python3
"""The sensor rod with its eigenvalue 0 (tests/verification/data/sensor_rod.yaml), simulated by
`pdeode run`, against a closed-form modal solution computed here.

The rod z_t = z_xx on (0, 1), z_x(0) = 0, z_x(1) = w1(t), z(x, 0) = 0, is driven by the free
oscillator w' = [[0, 1], [-1, 0]] w, w(0) = (1, 1), so w1 = cos t + sin t. In the modes
phi_0 = 1, phi_k = sqrt(2) cos(k pi x), mu_k = (k pi)^2:

    a_k' = -mu_k a_k + phi_k(1) w1(t),   y = z(0, t) = sum_k phi_k(0) a_k,

and each a_k is a closed-form convolution. The mode k = 0 (the eigenvalue 0 the observer design
moves into the ODE) integrates w1: the simulated PDE keeps it, so y is what the real rod
measures. The series alternates with terms ~ 2/mu_k: K = 20000 modes leave < 1e-9.

Checks: the stored w is the exact oscillator (integrator tolerances), and the stored y converges
to the modal y at second order in the grid (finite differences, N = 50 -> 100 -> 200).
Usage: sensor_rod_modal_reference.py PDEODE_CLI SCENARIO SCRATCH_DIR
"""
import os
import subprocess
import sys

import h5py
import numpy as np


def modal_output(t, modes=20000):
    k = np.arange(1, modes + 1, dtype=float)
    mu = (k * np.pi) ** 2
    sign = np.where(k % 2 == 1, -1.0, 1.0)

    def convolution(m, tt):  # int_0^t e^{-m (t - s)} (cos s + sin s) ds
        decay = np.exp(-m * tt)
        cos_part = (m * np.cos(tt) + np.sin(tt) - m * decay) / (m * m + 1.0)
        sin_part = (m * np.sin(tt) - np.cos(tt) + decay) / (m * m + 1.0)
        return cos_part + sin_part

    y = np.empty_like(t)
    for i, tt in enumerate(t):
        y[i] = convolution(0.0, tt) + np.sum(2.0 * sign * convolution(mu, tt))
    return y


def run(cli, scenario, folder, resolution):
    out = os.path.join(folder, f"sensor_rod_{resolution}.h5")
    result = subprocess.run([cli, "--log-level", "warn", "run", scenario, "-o", out, "--force",
                             "--set", f"pde.resolution={resolution}"], capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"pdeode run failed ({result.returncode}): {result.stderr}")
    with h5py.File(out, "r") as f:
        return np.asarray(f["/trajectory/t"]).reshape(-1), np.asarray(f["/trajectory/w"]), \
            np.asarray(f["/trajectory/y"])[:, 0]


def main():
    cli, scenario, folder = sys.argv[1:4]
    os.makedirs(folder, exist_ok=True)
    errors = []
    for resolution in (50, 100, 200):
        t, w, y = run(cli, scenario, folder, resolution)
        exact_w = np.column_stack([np.cos(t) + np.sin(t), np.cos(t) - np.sin(t)])
        w_error = np.max(np.abs(w - exact_w))
        reference = modal_output(t)
        errors.append(np.max(np.abs(y - reference)) / np.max(np.abs(reference)))
        print(f"N = {resolution}: max |w - exact| = {w_error:.2e}, max |y - modal| / max |y| = {errors[-1]:.3e}")
        # rtol 1e-8 is a local tolerance; over three periods BDF's global error reaches ~1e-6
        # (observed 1.2e-6), so 1e-5 separates integration error from a wrong plant.
        if w_error > 1e-5:
            sys.exit(f"the plant state is not the exact oscillator: {w_error:.2e}")
    orders = [np.log2(errors[i] / errors[i + 1]) for i in range(len(errors) - 1)]
    print("observed orders: " + ", ".join(f"{o:.2f}" for o in orders))
    # Second-order finite differences: 2 expected, 1.7 leaves room for the integrator's share.
    if min(orders) < 1.7 or errors[-1] > 1e-3:
        sys.exit("the simulated sensor rod does not converge to the modal solution at second order")
    print("ok")


if __name__ == "__main__":
    main()
