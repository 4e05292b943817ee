"""pdeode.run's progress callback and its interruption: the callback sees the integration advance
to t_end; an exception it raises, or Ctrl-C (SIGINT, a KeyboardInterrupt), stops the integration
at the next output time, is raised from pdeode.run, and leaves a kept run file `failed`, never
`complete`. The Ctrl-C case runs in a child interpreter, so that a signal cannot reach pytest."""
import os
import subprocess
import sys
import textwrap

import h5py
import pytest

import pdeode

EX51 = {"simulation.t_end": 4.0}


def test_progress_advances_to_t_end(scenario, tmp_path):
    seen = []
    pdeode.run(scenario("natarajan_ex51"), output=tmp_path / "run.h5", overrides=EX51,
               progress=lambda t, t_end: seen.append((t, t_end)))
    assert seen, "the callback was never called"
    times = [t for t, _ in seen]
    assert times == sorted(times) and times[-1] == 4.0
    assert all(t_end == 4.0 for _, t_end in seen)


def test_an_exception_in_the_callback_stops_the_run(scenario, tmp_path):
    class Stop(Exception):
        pass

    def stop(t, t_end):
        if t > 1.0:
            raise Stop(f"enough at t = {t}")

    with pytest.raises(Stop, match="enough at t = "):
        pdeode.run(scenario("natarajan_ex51"), output=tmp_path / "run.h5", overrides=EX51, progress=stop)
    with h5py.File(tmp_path / "run.h5", "r") as f:
        status = f.attrs["status"]
    assert status.startswith("failed: interrupted: the progress callback raised") and "enough at t" in status
    with pytest.raises(TypeError, match="progress must be a callable"):
        pdeode.run(scenario("natarajan_ex51"), overrides=EX51, progress=3)


def test_ctrl_c_stops_a_long_run_at_once(source_dir, tmp_path):
    # Example 5.1 at N = 2000 to t_end = 3000: its integration takes about 3.7 s here. SIGINT comes
    # 0.3 s after the integration started (the first progress call), so it lands inside it
    # whatever the design took; a timer from the start could land after the run, while the
    # finished file is read back.
    child = textwrap.dedent(f"""
        import os, signal, threading, time
        import pdeode
        sent = []
        def interrupt():
            sent.append(time.perf_counter())
            os.kill(os.getpid(), signal.SIGINT)
        timer = []
        def progress(t, t_end):
            if not timer:
                timer.append(threading.Timer(0.3, interrupt))
                timer[0].start()
        try:
            pdeode.run({str(source_dir / "scenarios" / "natarajan_ex51.yaml")!r}, output={str(tmp_path / "run.h5")!r},
                       overrides={{"simulation.t_end": 3000, "pde.resolution": 2000, "storage.profiles.nodes": "none"}},
                       progress=progress)
            print("FINISHED", 0)
        except KeyboardInterrupt:
            print("INTERRUPTED", time.perf_counter() - sent[0])
    """)
    done = subprocess.run([sys.executable, "-c", child], capture_output=True, text=True, timeout=120,
                          env=dict(os.environ))
    assert done.returncode == 0, done.stderr[-2000:]
    word, seconds = done.stdout.split()[-2:]
    assert word == "INTERRUPTED", done.stdout
    # Measured 0.006-0.09 s (the next output time, then the file is closed); 2 s leaves room for a loaded
    # machine and still tells an interrupt from a run that went on to its end.
    assert float(seconds) < 2.0, seconds
    with h5py.File(tmp_path / "run.h5", "r") as f:
        assert f.attrs["status"] == "failed: interrupted: a signal (e.g. Ctrl-C) reached Python"
