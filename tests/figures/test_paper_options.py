"""The figure library's curve styles, plate scales and paper options (python/pdeode/figures.py,
docs/figures.md), through the scripts (tools/plot.py, plot_compare.py, plot_report.py) and in the
Figures the library returns.

Every check compares the figure with something computed independently of the drawing: the size
in pixels with inches x 200 dpi, a snapshot's colour limits with max |z| read from the run file
with h5py, the time limits with the window asked for, the GIF's colours with the exact nearest
palette colour found by brute force.
"""
import csv
import os
import re
import subprocess
import sys

import h5py
import numpy as np
import pytest
from matplotlib.colors import to_rgb

TOOLS = os.path.join(os.environ["PDEODE_SOURCE_DIR"], "tools")
sys.path.insert(0, TOOLS)
import plot  # noqa: E402  (loads the library by its file, as the installed scripts do)

figures = plot.figures
CLI = os.environ["PDEODE_CLI"]
SCENARIOS = os.path.join(os.environ["PDEODE_SOURCE_DIR"], "scenarios")


def run(*arguments):
    result = subprocess.run([str(a) for a in arguments], capture_output=True, text=True, timeout=240)
    assert result.returncode == 0, result.stderr
    return result


def script(name, *arguments):
    return subprocess.run([sys.executable, os.path.join(TOOLS, name), *map(str, arguments)],
                          capture_output=True, text=True, timeout=240)


def assert_refused(result, name, *words):
    """A refusal: status 2 and one line on stderr naming the option."""
    assert result.returncode == 2, result.stderr
    message = result.stderr.strip()
    assert message.startswith(f"{name}: error: ") and "\n" not in message, message
    for word in words:
        assert word in message, (word, message)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """A small plate (10 x 5 cells, t_end = 2, profiles every 0.05) and Example 5.2 (observer, t_end = 6)."""
    folder = tmp_path_factory.mktemp("paper")
    plate, rod = folder / "plate.h5", folder / "ex52.h5"
    run(CLI, "run", os.path.join(SCENARIOS, "heat_plate_ex51.yaml"), "-o", plate, "--set", "pde.resolution=10",
        "--set", "simulation.t_end=2")
    run(CLI, "run", os.path.join(SCENARIOS, "natarajan_ex52.yaml"), "-o", rod, "--set", "pde.resolution=40",
        "--set", "simulation.t_end=6")
    return {"plate": plate, "rod": rod}


# ------------------------------------------------------------------------------------------------
# Twelve curves, twelve styles

def test_twelve_curve_styles_are_pairwise_distinct_also_in_grey():
    styles = [figures.design_style(i) for i in range(figures.MAX_CURVES)]
    assert figures.MAX_CURVES == 12
    assert len({(to_rgb(s["color"]), s["linestyle"], s["marker"]) for s in styles}) == 12
    assert len({to_rgb(s["color"]) for s in styles}) == 12
    # Grey-scale print keeps line style and marker only: those pairs alone must differ too.
    assert len({(s["linestyle"], s["marker"]) for s in styles}) == 12


def sweep(lengths, poles):
    """A summary.csv's header and rows: decay rate against length for each pole (a made-up law)."""
    header = ["run_id", "pde.parameters.length", "design.pole", "status", "message", "decay_rate_spectrum"]
    rows = [[f"r{i}_{j}", str(length), str(pole), "complete", "", str(pole / length)]
            for i, length in enumerate(lengths) for j, pole in enumerate(poles)]
    return header, rows


def data_lines(axes):
    return [line for line in axes.get_lines() if not line.get_label().startswith("_")]


def test_a_report_with_seven_lines_draws_seven_styles(tmp_path):
    """Before, styles repeated after 4 lines: the 5th was drawn as the 1st."""
    header, rows = sweep([0.5, 1, 2, 3], [1, 2, 3, 4, 5, 6, 7])
    figure = figures.report_figure(header, rows, "pde.parameters.length", "decay_rate_spectrum")
    lines = data_lines(figure.axes[0])
    assert len(lines) == 7
    assert len({(to_rgb(line.get_color()), line.get_linestyle(), line.get_marker()) for line in lines}) == 7
    assert len({(line.get_linestyle(), line.get_marker()) for line in lines}) == 7
    assert all(line.get_marker() not in (None, "None", "") for line in lines)  # a report draws its points
    # The drawn points are the rows' values: pole / length on each line.
    for line in lines:
        pole = float(line.get_label().split("=")[1])
        assert np.allclose(line.get_ydata(), pole / np.asarray(line.get_xdata()))

    # The script draws the same: seven legend entries in its SVG.
    summary = tmp_path / "summary.csv"
    with open(summary, "w", newline="") as stream:
        csv.writer(stream).writerows([header] + rows)
    svg = tmp_path / "report.svg"
    assert script("plot_report.py", summary, "--x", "pde.parameters.length", "--y", "decay_rate_spectrum",
                  "-o", svg).returncode == 0
    assert len(re.findall(r">design\.pole=\d</text>", svg.read_text())) == 7


def test_more_lines_than_styles_are_refused(tmp_path):
    header, rows = sweep([1, 2], list(range(1, 14)))
    with pytest.raises(figures.BadInput, match="13 lines"):
        figures.report_figure(header, rows, "pde.parameters.length", "decay_rate_spectrum")


# ------------------------------------------------------------------------------------------------
# Plate snapshots: each on its own scale, one shared, or a number

def stored_profile(path):
    with h5py.File(path, "r") as run_file:
        return run_file["trajectory/z/t"][:], run_file["trajectory/z/z"][:]


def snapshots_of(figure):
    """(time, colour limits) of each snapshot: the axes whose title starts with $t = ...$."""
    found = []
    for axes in figure.axes:
        match = re.match(r"\$t = ([0-9.e+-]+)\$", axes.get_title())
        if match:
            mesh = axes.collections[0]
            found.append((float(match.group(1)), mesh.norm.vmin, mesh.norm.vmax, mesh))
    return found


def test_each_snapshot_has_the_colour_limits_of_its_own_max(files):
    t, z = stored_profile(files["plate"])
    figure = figures.run_figure(figures.run_from_file(files["plate"]), "profile")
    snapshots = snapshots_of(figure)
    assert [time for time, *_ in snapshots] == [0, 0.2, 0.5, 1, 2]
    for time, low, high, mesh in snapshots:
        largest = np.abs(z[np.argmin(np.abs(t - time))]).max()
        expected = largest if largest > 0 else 1.0  # t = 0: at rest, drawn white on +-1
        assert high == pytest.approx(expected, rel=1e-12) and low == pytest.approx(-expected, rel=1e-12), time
        # Smooth, not blocks: the mesh's corners are the nodes themselves (colours interpolated
        # between them), not one more than the nodes in each direction (a cell of one colour per node).
        assert mesh.get_coordinates().shape[:2] == z.shape[1:]
    assert len({round(high, 12) for _, _, high, _ in snapshots}) == 5  # five different scales
    assert max(high for _, _, high, _ in snapshots) / min(high for _, _, high, _ in snapshots[1:]) > 1.01


def test_shared_and_numeric_scales(files):
    t, z = stored_profile(files["plate"])
    run_data = figures.run_from_file(files["plate"])
    shared = snapshots_of(figures.run_figure(run_data, "profile", options=figures.PaperOptions(scale="shared")))
    rows = [np.argmin(np.abs(t - time)) for time, *_ in shared]
    assert all(high == pytest.approx(np.abs(z[rows]).max(), rel=1e-12) for _, _, high, _ in shared)
    fixed = snapshots_of(figures.run_figure(run_data, "profile", options=figures.PaperOptions(scale=0.3)))
    assert all((low, high) == (-0.3, 0.3) for _, low, high, _ in fixed)


def test_scale_and_snapshot_options_on_the_command_line(files, tmp_path):
    out = tmp_path / "x.png"
    for bad in ("-1", "0", "nan", "big"):
        assert_refused(script("plot.py", files["plate"], "--scale", bad, "-o", out), "plot.py", f"--scale {bad}",
                       "each, shared or a positive number")
    assert script("plot.py", files["plate"], "--panel", "profile", "--scale", "0.3", "-o", out).returncode == 0
    assert not (tmp_path / "refused.png").exists()


def test_gif_frames_keep_a_smooth_profiles_shades(files, tmp_path):
    """The GIF maps each colour to its nearest palette colour exactly (checked against brute force),
    and a palette gives the part of the map a frame's profile spans its own levels: a late, nearly
    uniform frame keeps many shades (the even 192-level palette kept 1 to 6 on Example 5.1's plate)."""
    from PIL import Image
    generator = np.random.default_rng(7)
    palette = figures.gif_palette((0.6, 0.7))
    image = generator.integers(0, 256, size=(40, 30, 3), dtype=np.uint8)
    brute = ((image[:, :, None, :].astype(int) - palette[None, None].astype(int)) ** 2).sum(axis=3)
    assert np.array_equal(palette[figures.nearest_colours(image, palette)], palette[brute.argmin(axis=2)])

    gif = tmp_path / "plate.gif"
    assert script("plot.py", files["plate"], "--animate", gif).returncode == 0
    with Image.open(gif) as movie:
        movie.seek(movie.n_frames - 1)
        frame = np.asarray(movie.convert("RGB")).astype(int)
    height, width, _ = frame.shape
    plate_region = frame[int(0.3 * height):int(0.7 * height), int(0.2 * width):int(0.7 * width)]
    assert len(np.unique(plate_region.reshape(-1, 3), axis=0)) >= 20


# ------------------------------------------------------------------------------------------------
# Paper options

def png_size(path):
    from PIL import Image
    with Image.open(path) as image:
        return image.size


def test_size_sets_the_figure_in_inches(files, tmp_path):
    default, sized = tmp_path / "default.png", tmp_path / "sized.png"
    assert script("plot.py", files["rod"], "--panel", "state", "-o", default).returncode == 0
    assert script("plot.py", files["rod"], "--panel", "state", "--size", "3.4,2.4", "-o", sized).returncode == 0
    assert png_size(default) == (round(4.8 * 200), round(3.0 * 200))
    assert png_size(sized) == (round(3.4 * 200), round(2.4 * 200))
    plate = tmp_path / "plate.png"  # a plate's height is fitted unless a size is given
    assert script("plot.py", files["plate"], "--size", "7,5", "-o", plate).returncode == 0
    assert png_size(plate) == (1400, 1000)


def test_no_title_and_font_size(files, tmp_path):
    titled, bare = tmp_path / "titled.svg", tmp_path / "bare.svg"
    assert script("plot.py", files["rod"], "-o", titled).returncode == 0
    assert script("plot.py", files["rod"], "--no-title", "--font-size", "7", "-o", bare).returncode == 0
    assert "natarajan_ex52" in titled.read_text() and "natarajan_ex52" not in bare.read_text()
    def sizes(path):
        return [float(size) for size in re.findall(r"font: ([0-9.]+)px", path.read_text())]  # SVG: 1 px = 1 pt

    # Labels and ticks at the size asked for; legends one point smaller, a figure title 1.2 times larger.
    assert max(set(sizes(titled)), key=sizes(titled).count) == 10
    assert max(set(sizes(bare)), key=sizes(bare).count) == 7 and max(sizes(bare)) <= 1.2 * 7
    plate = tmp_path / "plate.svg"
    assert script("plot.py", files["plate"], "--panel", "profile", "--no-title", "-o", plate).returncode == 0
    assert "heat_plate_ex51" not in plate.read_text() and "<!-- $t = 0.5$ -->" in plate.read_text()


def test_window_limits_the_time_axes_and_the_data(files):
    run_data = figures.run_from_file(files["rod"])
    figure = figures.run_figure(run_data, "all", options=figures.PaperOptions(window=(1.0, 3.0)))
    time_axes = [axes for axes in figure.axes if axes.get_xlabel() == "time $t$ [s]"]  # the run file says t is in s
    assert len(time_axes) == 3
    for axes in time_axes:
        assert axes.get_xlim() == (1.0, 3.0)
        for line in data_lines(axes) or axes.get_lines()[:1]:
            x = np.asarray(line.get_xdata(), dtype=float)
            assert x.min() >= 1.0 - 1e-9 and x.max() <= 3.0 + 1e-9 and x.size > 2
    profile_axes = [axes for axes in figure.axes if axes.get_ylabel() == "time $t$ [s]"][0]
    assert profile_axes.get_ylim() == pytest.approx((1.0, 3.0))  # the space-time image: the window's rows

    plate = figures.run_figure(figures.run_from_file(files["plate"]), "profile",
                               options=figures.PaperOptions(window=(1.0, 2.0)))
    assert [time for time, *_ in snapshots_of(plate)] == [1, 1.1, 1.25, 1.5, 2]  # the fractions of the window


def test_log_puts_the_signals_on_log_scales(files, tmp_path):
    figure = figures.run_figure(figures.run_from_file(files["rod"]), "all", options=figures.PaperOptions(log=True))
    scales = {axes.get_ylabel(): axes.get_yscale() for axes in figure.axes}
    assert scales["estimation error $e(t)$"] == "symlog" and scales["measured output $y(t)$"] == "symlog"
    assert scales["$\\|e(t)\\|$"] == "log"
    linear, logarithmic = tmp_path / "linear.svg", tmp_path / "log.svg"
    assert script("plot.py", files["rod"], "--panel", "state", "-o", linear).returncode == 0
    assert script("plot.py", files["rod"], "--panel", "state", "--log", "-o", logarithmic).returncode == 0
    assert "10^{" not in linear.read_text() and "10^{" in logarithmic.read_text()  # decades on the ticks


def test_report_log_and_window(tmp_path):
    header, rows = sweep([0.5, 1, 2, 3], [1, 2])
    figure = figures.report_figure(header, rows, "pde.parameters.length", "decay_rate_spectrum",
                                   figures.PaperOptions(log=True, window=(0.9, 2.5), title=False))
    axes = figure.axes[0]
    assert axes.get_yscale() == "log" and axes.get_title() == ""
    assert all(list(line.get_xdata()) == [1.0, 2.0] for line in data_lines(axes))
    rows[0][-1] = "-0.5"
    with pytest.raises(figures.BadInput, match="--log: decay_rate_spectrum has values <= 0"):
        figures.report_figure(header, rows, "pde.parameters.length", "decay_rate_spectrum",
                              figures.PaperOptions(log=True))


@pytest.mark.parametrize("arguments, words", [
    (["--size", "3"], ["--size 3", "2 numbers"]),
    (["--size", "0.2,2"], ["--size 0.2,2", "between 1 and 40 inches"]),
    (["--size", "inf,2"], ["--size inf,2"]),
    (["--font-size", "big"], ["--font-size big"]),
    (["--font-size", "100"], ["--font-size 100", "between 4 and 40 points"]),
    (["--window", "3,1"], ["--window 3,1", "start before the end"]),
    (["--window", "1"], ["--window 1"]),
    (["--window", "50,60"], ["--window 50,60", "the run spans [0, 6]"]),
])
def test_bad_paper_options_are_one_line_and_exit_2(files, tmp_path, arguments, words):
    out = tmp_path / "x.png"
    assert_refused(script("plot.py", files["rod"], *arguments, "-o", out), "plot.py", *words)
    assert not out.exists()


def test_compare_and_report_take_the_paper_options(files, tmp_path):
    prefix = tmp_path / "overlay"
    first = files["rod"]
    drawn = script("plot_compare.py", first, first, "-o", prefix, "--format", "png", "--size", "3.4,2.4",
                   "--no-title", "--window", "0,3", "--log")
    assert drawn.returncode == 0, drawn.stderr
    assert png_size(tmp_path / "overlay_norm.png") == (680, 480) and png_size(tmp_path / "overlay_u.png") == (680, 480)
    assert_refused(script("plot_compare.py", first, "-o", prefix, "--font-size", "1"), "plot_compare.py",
                   "--font-size 1")
    header, rows = sweep([1, 2], [1])
    summary = tmp_path / "summary.csv"
    with open(summary, "w", newline="") as stream:
        csv.writer(stream).writerows([header] + rows)
    assert_refused(script("plot_report.py", summary, "--x", "pde.parameters.length", "--y", "decay_rate_spectrum",
                          "--size", "a,b", "-o", tmp_path / "r.png"), "plot_report.py", "--size a,b")
    sized = tmp_path / "r.png"
    assert script("plot_report.py", summary, "--x", "pde.parameters.length", "--y", "decay_rate_spectrum",
                  "--size", "4,3", "-o", sized).returncode == 0
    assert png_size(sized) == (800, 600)
