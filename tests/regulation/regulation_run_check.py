#!/usr/bin/env python3
"""`pdeode run` on Example 5.1's regulation problem (state feedback, N = 400) against the
independent modal reference regulation_modal_reference.py.

    regulation_run_check.py PDEODE_CLI SCENARIO WORKDIR

Checks, each against a bound with its reason:
  - K equals the reference's to 1e-6 relative (a single-input placement is unique; both use the
    exact Pi B, pdeode by contour quadrature, the reference by a modal sum and a contour);
  - e(t) at t = 0, 0.5, ..., 20 agrees to 1e-5 (the finite-difference rod's O(h^2) error is
    about 4e-7 at N = 400, the reference's mode truncation at M = 3000 about 5e-8, both
    integrators run at rtol 1e-10 or tighter);
  - |e(20)| < 1e-2 |e|max and the verification's regulation transfer below 1e-10 relative.
"""
import json
import os
import subprocess
import sys

if os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3"):
    os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regulation_modal_reference as reference  # noqa: E402

MODES = 3000


def main():
    cli, scenario, workdir = sys.argv[1:4]
    os.makedirs(workdir, exist_ok=True)
    output = os.path.join(workdir, "ex51_state.h5")
    subprocess.run([cli, "run", scenario, "-o", output, "--force", "--json"], check=True, stdout=subprocess.DEVNULL)
    with h5py.File(output, "r") as run:
        t = run["trajectory/t"][:].ravel()
        e = run["trajectory/regulation_error"][:, 0]
        K = run["design/K"][:].ravel()
        relative = run["verification/regulation_transfer_relative"][:]
        status = run.attrs["status"]
    assert (status.decode() if isinstance(status, bytes) else status) == "complete"
    pib, K_ref = reference.design()
    assert np.allclose(t, reference.T_OUT), "output times differ from the reference's"
    K_error = np.max(np.abs(K - K_ref)) / np.max(np.abs(K_ref))
    assert K_error < 1e-6, f"K = {K} differs from the reference {K_ref} by {K_error:.1e} (relative)"
    e_ref = reference.simulate(MODES, K_ref)["e"]
    difference = np.max(np.abs(e - e_ref))
    assert difference < 1e-5, f"e(t) differs from the modal reference by {difference:.2e} (bound 1e-5)"
    assert abs(e[-1]) < 1e-2 * np.max(np.abs(e)), f"|e(20)| = {abs(e[-1]):.3e} has not decayed"
    assert np.all(relative < 1e-10), f"regulation transfer {relative} not below 1e-10 (relative)"
    print(json.dumps({"K_relative_error": K_error, "max_e_difference": difference, "e_end": abs(e[-1]),
                      "transfer_relative": relative.tolist()}))


if __name__ == "__main__":
    main()
