"""The plot scripts (tools/plot.py, plot_compare.py, plot_report.py) and the figure library they
share with pdeode.plot (python/pdeode/figures.py, docs/figures.md), on run files written by the
build's pdeode.

SVG output keeps its text as text, so what a reader sees (titles, axis labels, legend entries)
is checked in the file itself; line styles are checked as the dash patterns of the curves.
A plate's snapshots and the animations are checked on a small plate (10 x 5 cells, t_end = 2).
The curve styles, plate scales and paper options have their own file, test_paper_options.py.
"""
import csv
import os
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest

TOOLS = os.path.join(os.environ["PDEODE_SOURCE_DIR"], "tools")
sys.path.insert(0, TOOLS)
import plot  # noqa: E402  (loads the library by its file, as the installed scripts do)

figures = plot.figures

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
    assert result.returncode == 2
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


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """A small plate and a small rod: 41 and 21 stored profile rows."""
    folder = tmp_path_factory.mktemp("small")
    plate = folder / "plate.h5"
    run(CLI, "run", os.path.join(SCENARIOS, "heat_plate_ex51.yaml"), "-o", str(plate), "--set", "pde.resolution=10",
        "--set", "simulation.t_end=2")
    rod = folder / "rod.h5"
    run(CLI, "run", os.path.join(SCENARIOS, "natarajan_ex51.yaml"), "-o", str(rod), "--set", "pde.resolution=20",
        "--set", "simulation.t_end=1")
    return {"plate": plate, "rod": rod}


def plot_py(*arguments):
    return subprocess.run([sys.executable, os.path.join(TOOLS, "plot.py"), *map(str, arguments)],
                          capture_output=True, text=True, timeout=240)


def axes_count(svg_text):
    return len(re.findall(r"<g id=\"axes_\d+\"", svg_text))


def assert_refused(result, *words):
    """A refusal: status 2 and one line on stderr naming the problem."""
    assert result.returncode == 2, result.stderr
    message = result.stderr.strip()
    assert message.startswith("plot.py: error: ") and "\n" not in message, message
    for word in words:
        assert word in message, (word, message)


def test_plate_snapshots_each_on_its_own_centred_scale(small, tmp_path):
    svg = tmp_path / "snapshots.svg"
    result = plot_py(small["plate"], "--panel", "profile", "-o", svg)
    assert result.returncode == 0 and not result.stderr, result.stderr  # no layout warnings either
    text = svg.read_text()
    assert "heat_plate_ex51" in text and SCENARIOS not in text
    for time in ("0", "0.2", "0.5", "1", "2"):  # the default snapshots: 0, 1/10, 1/4, 1/2 and all of t_end = 2
        assert f"<!-- $t = {time}$ -->" in text, time
    assert "z = 0" in text and text.count("|z| ≤ ") == 4  # at rest at t = 0; each other one states its max
    assert "z / max |z|" in text  # the one colour bar is the scale relative to each snapshot's max
    assert "<!-- position $x$" in text and "<!-- position $y$" in text  # (with the units the file states)
    assert axes_count(text) == 5 + 1  # five snapshots and one colour bar

    shared = tmp_path / "shared.svg"
    assert plot_py(small["plate"], "--panel", "profile", "--scale", "shared", "-o", shared).returncode == 0
    text = shared.read_text()
    assert "<!-- z$(x, y, t)$ -->" in text  # the colour bar: the profile's name; units "1" add nothing
    assert "|z| ≤ " not in text


def test_plate_grid_keeps_the_time_panels(small, tmp_path):
    svg = tmp_path / "all.svg"
    result = plot_py(small["plate"], "-o", svg)
    assert result.returncode == 0 and not result.stderr, result.stderr
    text = svg.read_text()
    for label in ("plant state", "control", "time $t$", "$t = 0.5$", "z / max |z|", "position $y$",
                  "heat_plate_ex51 — Sylvester: Theorem 3.7 output feedback"):
        assert label in text, label
    assert axes_count(text) == 3 + 5 + 1


def test_plate_snapshot_times_are_chosen_and_checked(small, tmp_path):
    svg = tmp_path / "times.svg"
    result = plot_py(small["plate"], "--panel", "profile", "--times", "1,0.33", "-o", svg)
    assert result.returncode == 0, result.stderr
    assert "0.33 -> 0.35" in result.stdout  # not a stored row (every 0.05): moved, and said so
    text = svg.read_text()
    assert "$t = 0.35$" in text and "$t = 1$" in text and "$t = 0.2$" not in text
    assert axes_count(text) == 2 + 1

    refused = tmp_path / "refused.svg"
    assert_refused(plot_py(small["plate"], "--panel", "profile", "--times", "0,3", "-o", refused),
                   "--times 3", "outside the stored profile times [0, 2]")
    assert_refused(plot_py(small["plate"], "--times", "soon", "-o", refused), "--times soon")
    assert_refused(plot_py(small["rod"], "--times", "0.5", "-o", refused), "no plate profile")
    assert not refused.exists()


def test_animation_frames_are_capped_and_told_apart():
    assert list(figures.frame_rows(41)) == list(range(41))
    rows = figures.frame_rows(401)
    assert len(rows) == figures.MAX_FRAMES == 200 and rows[0] == 0 and rows[-1] == 400
    assert len(set(figures.frame_times(np.linspace(0.0, 20.0, 401)[rows]))) == 200


@pytest.mark.parametrize("case, frames", [("plate", 41), ("rod", 21)])
def test_gif_animation(small, tmp_path, case, frames):
    from PIL import Image  # Pillow: matplotlib's own dependency
    gif = tmp_path / f"{case}.gif"
    result = plot_py(small[case], "--animate", gif)
    assert result.returncode == 0, result.stderr
    assert f"({frames} frames)" in result.stdout
    assert not (tmp_path / f"{case}.png").exists() and not small[case].with_suffix(".png").exists()  # no figure
    with Image.open(gif) as movie:
        assert movie.format == "GIF"
        assert movie.n_frames == frames  # every stored profile row, each a frame (titles differ)
        width, height = movie.size
        assert 400 <= width <= 1000 and 150 <= height <= 800, movie.size
        assert movie.info["duration"] == 50  # --fps 20


def test_mp4_animation_or_one_line_refusal(small, tmp_path):
    mp4 = tmp_path / "plate.mp4"
    result = plot_py(small["plate"], "--animate", mp4)
    if shutil.which("ffmpeg"):
        assert result.returncode == 0, result.stderr
        assert mp4.read_bytes()[4:8] == b"ftyp"
    else:
        assert_refused(result, "ffmpeg", ".gif")
        assert not mp4.exists()
    assert_refused(plot_py(small["plate"], "--animate", tmp_path / "plate.avi"), "'avi'", ".gif or .mp4")


def test_a_regulating_run_draws_outputs_against_references(tmp_path):
    """Regulation (docs/regulation.md): y against r per channel, |e| on a log scale; also for a PDE
    alone, whose run file has no plant state w."""
    for name, overrides in (("regulation_ex51", ["--set", "pde.resolution=40", "--set", "simulation.t_end=10"]),
                            ("regulation_plate_alone", ["--set", "pde.resolution=8", "--set", "simulation.t_end=2"])):
        output = tmp_path / f"{name}.h5"
        run(CLI, "run", os.path.join(SCENARIOS, f"{name}.yaml"), "-o", str(output), *overrides)
        svg = tmp_path / f"{name}.svg"
        run(sys.executable, os.path.join(TOOLS, "plot.py"), str(output), "-o", str(svg))
        text = svg.read_text()
        assert "reference" in text and "regulated output" in text, name
        assert "e(t)" in text, name  # the norm panel draws |e(t)|
        assert "plant state" not in text, name


def test_byte_damage_never_takes_a_plot_script_down(tmp_path, capsys):
    """Three random bytes changed anywhere in a run file, 300 fixed seeds: a few make libhdf5
    itself crash on a string attribute (3 of 400 in our measurements), which killed plot.py with a
    signal. Each is now read first in a forked child: the file plots, or plot.py exits 2 with one
    line, the crashes among them saying so; never a traceback."""
    import random
    good = tmp_path / "good.h5"
    run(CLI, "run", os.path.join(SCENARIOS, "natarajan_ex51.yaml"), "-o", str(good), "--set", "pde.resolution=10",
        "--set", "simulation.t_end=2")
    original = good.read_bytes()
    outcomes = {"read": 0, "refused": 0, "crash caught": 0}
    for seed in range(1, 301):
        damaged = bytearray(original)
        generator = random.Random(seed)
        for _ in range(3):
            damaged[generator.randrange(len(damaged))] = generator.randrange(256)
        path = tmp_path / "damaged.h5"
        path.write_bytes(bytes(damaged))
        capsys.readouterr()
        try:
            figures.read_isolated("plot.py", str(path), figures.run_from_file)
            outcomes["read"] += 1
        except figures.BadInput as refusal:  # plot.py prints it as its one line and exits 2
            assert "\n" not in str(refusal), refusal
            outcomes["refused"] += 1
        except SystemExit as exit_:
            assert exit_.code == 2
            error = capsys.readouterr().err
            assert error.count("\n") == 1 and error.startswith("plot.py: error: "), error
            outcomes["crash caught" if "crashed libhdf5" in error else "refused"] += 1
    with capsys.disabled():
        print(outcomes)
    assert sum(outcomes.values()) == 300
