"""The plot scripts (tools/plot.py, plot_compare.py, plot_report.py) and their shared conventions
(tools/pdeode_figures.py, docs/figures.md), on run files written by the build's pdeode.

SVG output keeps its text as text, so what a reader sees (titles, axis labels, legend entries)
is checked in the file itself; line styles are checked as the dash patterns of the curves.
"""
import csv
import os
import re
import subprocess
import sys

import numpy as np
import pytest

TOOLS = os.path.join(os.environ["PDEODE_SOURCE_DIR"], "tools")
sys.path.insert(0, TOOLS)
import pdeode_figures as figures  # noqa: E402

CLI = os.environ["PDEODE_CLI"]
SCENARIOS = os.path.join(os.environ["PDEODE_SOURCE_DIR"], "scenarios")


def run(*arguments):
    result = subprocess.run(list(arguments), capture_output=True, text=True, timeout=240)
    assert result.returncode == 0, result.stderr
    return result


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("runs")
    ex52 = folder / "ex52.h5"
    run(CLI, "run", os.path.join(SCENARIOS, "natarajan_ex52.yaml"), "-o", str(ex52), "--set", "pde.resolution=80")
    compare = folder / "compare"
    run(CLI, "compare", os.path.join(SCENARIOS, "compare_heat_dirichlet.yaml"), "-o", str(compare), "--set",
        "pde.resolution=40", "--set", "compare.margin.enabled=false")
    return {"ex52": ex52, "compare": compare, "folder": folder}


def test_design_labels_name_the_law():
    assert figures.design_label(
        "sylvester", "Theorem 3.4 state feedback with the Remark 3.8 input filter p/(s + p), p = 1") == \
        "Sylvester: Theorem 3.4 state feedback (+ Remark 3.8 filter)"
    assert figures.design_label("sylvester", "Theorem 3.7 output feedback (1 PDE mode(s) moved into the ODE)") == \
        "Sylvester: Theorem 3.7 output feedback"
    assert figures.design_label(
        "backstepping", "docs/backstepping.md §2a heat actuator (Krstic 2009 SCL) [derived]") == \
        "backstepping: heat actuator (Krstic 2009 SCL)"


def test_colour_scale_is_centred_on_zero():
    norm = figures.centred_norm(np.array([[0.01, -0.3], [0.2, np.nan]]))
    assert norm.vcenter == 0.0 and norm.halfrange == pytest.approx(0.3)
    assert norm(0.0) == pytest.approx(0.5)  # the middle of the map: white in RdBu_r


def test_single_panel_is_the_papers_figure_3(runs, tmp_path):
    svg = tmp_path / "figure3.svg"
    run(sys.executable, os.path.join(TOOLS, "plot.py"), str(runs["ex52"]), "--panel", "state", "-o", str(svg))
    text = svg.read_text()
    assert "natarajan_ex52" in text  # the scenario's name, not its path
    assert SCENARIOS not in text
    assert "estimation error" in text and "time" in text
    assert len(re.findall(r"<g id=\"axes_\d+\"", text)) == 1  # one panel
    pdf = tmp_path / "figure3.pdf"
    run(sys.executable, os.path.join(TOOLS, "plot.py"), str(runs["ex52"]), "--panel", "state", "-o", str(pdf))
    assert pdf.read_bytes().startswith(b"%PDF")


def test_grid_has_labelled_axes_and_colourbar(runs, tmp_path):
    svg = tmp_path / "all.svg"
    run(sys.executable, os.path.join(TOOLS, "plot.py"), str(runs["ex52"]), "-o", str(svg))
    text = svg.read_text()
    for label in ("measured output", "position", "displacement", "Sylvester: Theorem 4.4"):
        assert label in text, label


def test_unknown_format_is_refused(runs, tmp_path):
    result = subprocess.run([sys.executable, os.path.join(TOOLS, "plot.py"), str(runs["ex52"]), "-o",
                             str(tmp_path / "x.jpg")], capture_output=True, text=True)
    assert result.returncode != 0
    assert "unknown figure format 'jpg'" in result.stderr
    assert not (tmp_path / "x.jpg").exists()


def test_comparison_overlay_tells_designs_apart(runs, tmp_path):
    files = sorted(str(p) for p in runs["compare"].glob("*.h5"))
    assert len(files) == 2
    prefix = tmp_path / "overlay"
    run(sys.executable, os.path.join(TOOLS, "plot_compare.py"), *files, "-o", str(prefix), "--format", "svg")
    text = (tmp_path / "overlay_u.svg").read_text()
    assert "Sylvester: Theorem 3.4 state feedback (+ Remark 3.8 filter)" in text
    assert "backstepping: heat actuator (Krstic 2009 SCL)" in text
    assert "stroke-dasharray" in text  # the second design is dashed: coinciding curves stay visible
    assert "compare_heat_dirichlet" in text


def test_report_axes_are_readable(tmp_path):
    summary = tmp_path / "summary.csv"
    with open(summary, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["run_id", "perturb.generator_scale", "status", "message", "decay_rate_spectrum"])
        for i, (delta, rate) in enumerate([(0.0, 1.5), (0.1, 1.4), (0.2, 1.3)]):
            writer.writerow([f"r{i}", delta, "complete", "", rate])
    svg = tmp_path / "report.svg"
    run(sys.executable, os.path.join(TOOLS, "plot_report.py"), str(summary), "--x", "perturb.generator_scale", "--y",
        "decay_rate_spectrum", "-o", str(svg))
    text = svg.read_text()
    assert "generator_scale (perturb)" in text
    assert "decay rate (spectrum)" in text
