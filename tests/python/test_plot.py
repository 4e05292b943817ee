"""pdeode.plot (docs/python.md): the figure of tools/plot.py, drawn from a run's Dataset.

The Dataset path and the run-file path must give the same figure: the same axes with the same
labels and the same curves (tools/plot.py reads the file with h5py, pdeode.plot the Dataset that
pdeode.open_run made of it with xarray: two independent readers of one file)."""
import os
import subprocess
import sys

import numpy as np
import pytest

import pdeode
from pdeode import figures  # the library pdeode.plot draws with


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("plot")
    source = os.environ["PDEODE_SOURCE_DIR"]
    rod = folder / "ex52.h5"
    ran = pdeode.run(os.path.join(source, "scenarios", "natarajan_ex52.yaml"), output=rod,
                     overrides={"pde.resolution": 40, "simulation.t_end": 6})
    plate = folder / "plate.h5"
    pdeode.run(os.path.join(source, "scenarios", "heat_plate_ex51.yaml"), output=plate,
               overrides={"pde.resolution": 10, "simulation.t_end": 2})
    return {"rod": rod, "plate": plate, "ran": ran}


def curves(figure):
    """Each axes' labels and its lines' data, in order."""
    return [(axes.get_xlabel(), axes.get_ylabel(), [np.asarray(line.get_ydata(), dtype=float)
                                                    for line in axes.get_lines()]) for axes in figure.axes]


def test_plot_draws_the_figure_of_plot_py(runs, tmp_path):
    for name in ("rod", "plate"):
        from_dataset = pdeode.plot(pdeode.open_run(runs[name]))
        from_file = figures.run_figure(figures.run_from_file(str(runs[name])))
        assert len(from_dataset.axes) == len(from_file.axes) >= 4
        for (x_a, y_a, lines_a), (x_b, y_b, lines_b) in zip(curves(from_dataset), curves(from_file)):
            assert (x_a, y_a) == (x_b, y_b)
            assert len(lines_a) == len(lines_b)
            for a, b in zip(lines_a, lines_b):
                np.testing.assert_array_equal(a, b)
        # open_run's Dataset names no design: the scenario's name alone; the file's title adds the law.
        assert from_dataset._suptitle.get_text() == from_file._suptitle.get_text().split(" — ")[0]
    # pdeode.run's Dataset names it in its summary: the title is plot.py's.
    assert pdeode.plot(runs["ran"])._suptitle.get_text() == \
        figures.run_figure(figures.run_from_file(str(runs["rod"])))._suptitle.get_text() == \
        "natarajan_ex52 — Sylvester: Theorem 4.4 observer"


def test_plot_saves_and_takes_the_paper_options(runs, tmp_path):
    from PIL import Image
    output = tmp_path / "figure3.png"
    figure = pdeode.plot(pdeode.open_run(runs["rod"]), output=output, panel="state", size=(3.4, 2.4),
                         title=False, window=(1, 4), log=True, font_size=8)
    with Image.open(output) as image:
        assert image.size == (680, 480)  # 3.4 x 2.4 inches at 200 dpi
    axes = figure.axes[0]
    assert axes.get_title() == "" and axes.get_xlim() == (1.0, 4.0) and axes.get_yscale() == "symlog"
    assert axes.xaxis.label.get_fontsize() == 8
    snapshots = pdeode.plot(pdeode.open_run(runs["plate"]), panel="profile", times=[0.5, 1], scale=0.25)
    limits = [(a.collections[0].norm.vmin, a.collections[0].norm.vmax) for a in snapshots.axes
              if a.get_title().startswith("$t = ")]  # the snapshots, not the colour bar
    assert limits == [(-0.25, 0.25)] * 2


@pytest.mark.parametrize("options, words", [
    ({"size": (0, 2)}, "plot: size = 0,2"), ({"font_size": "big"}, "plot: font_size = 'big'"),
    ({"window": (3, 1)}, "plot: window = 3,1"), ({"scale": -1}, "plot: scale = -1"),
    ({"panel": "everything"}, "plot: panel 'everything'"), ({"output": "figure.jpg"}, "'jpg'"),
    ({"times": [100]}, "plot: times = 100: outside the stored profile times"), ({"log": "yes"}, "plot: log 'yes'"),
])
def test_bad_options_are_input_errors(runs, options, words):
    with pytest.raises(pdeode.InputError, match=words.replace("(", "\\(")):
        pdeode.plot(pdeode.open_run(runs["plate"]), **options)


def test_import_pdeode_does_not_load_matplotlib():
    """Only pdeode.plot needs matplotlib: `import pdeode` stays quick."""
    code = "import sys, pdeode; print('matplotlib' in sys.modules)"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.stdout.strip() == "False", result.stderr
