"""Characteristic stepping of a transport line through the whole pipeline (docs/integrators.md,
"Transport: stepping along the characteristics").

The predictor loop of scenarios/compare_transport_delay.yaml with first-order upwind (scheme
upwind1; integrator auto then steps along the characteristics) against the exact closed loop of
the continuous predictor u(t) = K w(t + 1): the line starts empty, so w(t) = e^{Et} w0 until the
first control arrives at t = 1, and w(t) = e^{(E + FK)(t - 1)} w(1) after, with K = [-0.5, -2.7]
placing sigma(E + FK) = {-1, -1.5} (trace -2.5, determinant 1.5). The inflow jumps at t = 0 (the
empty line against u(0) = K w(1)), so the oscillator's input jumps on arrival."""
import numpy as np
import pytest
import scipy.linalg

import pdeode

E = np.array([[0.0, 1.0], [-1.0, 0.2]])
F = np.array([[0.0], [1.0]])
K = np.array([[-0.5, -2.7]])
W0 = np.array([1.0, 0.0])


def exact(t):
    if t <= 1.0:
        return scipy.linalg.expm(E * t) @ W0
    return scipy.linalg.expm((E + F @ K) * (t - 1.0)) @ scipy.linalg.expm(E) @ W0


def max_error(scenario, overrides):
    ds = pdeode.run(scenario("compare_transport_delay"), overrides=overrides)
    reference = np.array([exact(t) for t in ds["t"].values])
    return float(np.abs(ds["w"].values - reference).max()), ds.pdeode.summary


def test_the_exact_loop_places_the_poles():
    assert sorted(np.linalg.eigvals(E + F @ K).real) == pytest.approx([-1.5, -1.0], abs=1e-12)


def test_characteristic_stepping_converges_at_first_order_through_the_arriving_jump(scenario):
    errors = []
    for cells in (100, 200, 400):
        error, summary = max_error(scenario, {"pde.resolution": cells, "pde.parameters.scheme": "upwind1",
                                              "simulation.integrator": "auto"})
        assert summary["integrator"]["method"] == "characteristic"
        assert summary["integrator"]["fixed_step"] == pytest.approx(1.0 / cells, rel=1e-12)
        assert summary["verification"].ok
        # The loop's spectrum is the semi-discrete one; it does not describe what was stepped.
        assert np.isnan(summary["metrics"]["decay_rate_spectrum"])
        assert summary["metrics"]["decay_rate_fit"] > 0.5
        errors.append(error)
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert orders.min() >= 0.95, (errors, orders)
    assert errors[-1] <= 4e-3
    # Second-order upwind under BDF smears the jump: order 2/3, about 4 times the error at N = 400.
    smeared, summary = max_error(scenario, {"pde.resolution": 400})
    assert summary["integrator"]["method"] == "bdf"
    assert smeared > 3.0 * errors[-1]


def test_characteristic_asked_for_a_loop_without_a_line_names_the_key(scenario):
    with pytest.raises(pdeode.InputError, match=r"simulation\.integrator.*upwind1"):
        pdeode.run(scenario("compare_transport_delay"), overrides={"pde.resolution": 40,
                                                                   "simulation.integrator": "characteristic"})


def test_a_max_step_below_the_cell_transit_leaves_characteristic_stepping(scenario):
    sets = {"pde.resolution": 40, "pde.parameters.scheme": "upwind1", "simulation.max_step": 0.01}
    ds = pdeode.run(scenario("compare_transport_delay"), overrides={**sets, "simulation.integrator": "auto"})
    assert ds.pdeode.summary["integrator"]["method"] == "rk4"
    with pytest.raises(pdeode.InputError,
                       match=r"max_step = 0\.01 is below the step along the characteristics, h/c = 0\.025"):
        pdeode.run(scenario("compare_transport_delay"), overrides={**sets, "simulation.integrator": "characteristic"})


@pytest.mark.parametrize("integrator", ["characteristic", "auto"])
def test_a_line_too_fast_for_its_output_interval_is_refused_before_the_run(scenario, integrator):
    # h/c = (1/40) / 1e9: 2.5e-11, about 1e9 steps per output interval. Refused like rk4's, at
    # the integrator key, where stepping would otherwise run for hours; `auto` tries rk4, which
    # refuses the same loop.
    sets = {"pde.resolution": 40, "pde.parameters.scheme": "upwind1", "pde.parameters.speed": 1e9,
            "simulation.integrator": integrator}
    with pytest.raises(pdeode.InputError, match=r"simulation\.integrator.*steps per output interval"):
        pdeode.run(scenario("compare_transport_delay"), overrides=sets)


def test_a_characteristic_run_that_overflows_fails_instead_of_completing(scenario):
    # The open cascade with a plant pole at 60: |w| ~ e^(60 t) passes 1e308 near t = 11.8, long
    # before t_end = 20. Such a run is a failed run, as it is for rk4, BDF and erk.
    sets = {"pde.resolution": 40, "pde.parameters.scheme": "upwind1", "simulation.integrator": "characteristic",
            "simulation.loop": "open", "plant.E": "[[60, 0], [0, 1]]", "simulation.t_end": 20,
            "simulation.dt_output": 0.1}
    with pytest.raises(pdeode.IntegrationError, match=r"characteristic stepping .*diverged before t = 1[12]\."):
        pdeode.run(scenario("compare_transport_delay"), overrides=sets)
