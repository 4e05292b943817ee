"""The scripts under examples/ run as a user runs them and write the figure formats they promise.

Numbers they print are checked against values known independently of pdeode: Example 5.2's
estimation error |e(0)| = |w(0)| = sqrt(5) (w_hat starts at 0) and |e(5)| ~ 0.121, |e(10)| ~ 8.3e-4
(an independent modal computation of the observer's error, to 2 digits); Example 5.1's
|w(0)| = sqrt(2)."""
import re
import subprocess
import sys

import pytest


def run_example(source_dir, name, output, *arguments):
    result = subprocess.run([sys.executable, str(source_dir / "examples" / name), "-o", str(output), *arguments],
                            capture_output=True, text=True, timeout=240)
    assert result.returncode == 0, result.stderr
    assert output.exists() and output.stat().st_size > 1000
    return result.stdout


def printed(stdout, name):
    return float(re.search(rf"\|{name}\| = (\S+)", stdout).group(1))


def test_figure2(source_dir, tmp_path):
    out = run_example(source_dir, "paper_figure.py", tmp_path / "figure2.pdf", "2")
    assert (tmp_path / "figure2.pdf").read_bytes().startswith(b"%PDF")
    assert printed(out, r"w\(0\)") == pytest.approx(2 ** 0.5, rel=1e-3)
    assert printed(out, r"w\(20\)") < 0.01 * printed(out, r"w\(0\)")


def test_figure3(source_dir, tmp_path):
    out = run_example(source_dir, "paper_figure.py", tmp_path / "figure3.svg", "3")
    assert b"<svg" in (tmp_path / "figure3.svg").read_bytes()[:1000]
    assert printed(out, r"e\(0\)") == pytest.approx(5 ** 0.5, rel=1e-3)
    assert printed(out, r"e\(5\)") == pytest.approx(0.121, rel=0.05)
    assert printed(out, r"e\(10\)") == pytest.approx(8.3e-4, rel=0.05)


def test_compare_designs(source_dir, tmp_path):
    out = run_example(source_dir, "compare_designs.py", tmp_path / "compare.png")
    assert (tmp_path / "compare.png").read_bytes().startswith(b"\x89PNG")
    assert re.search(r"^sylvester +-1\.0000", out, re.MULTILINE)
    assert re.search(r"^backstepping +-1\.50", out, re.MULTILINE)


def test_closed_loop_in_scipy(source_dir, tmp_path):
    out = run_example(source_dir, "closed_loop_in_scipy.py", tmp_path / "response.pdf")
    assert "closed loop: 406 states" in out
