"""Ctrl-C: stepping from Python stops at a step boundary with
KeyboardInterrupt and the simulation goes on; hfdem.run stops as the command
line does (a checkpoint and summary.json first), then raises KeyboardInterrupt."""
import json
import os
import signal
import threading

import numpy as np
import pytest
import yaml

from conftest import SMALL


def sigint_after(seconds):
    t = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    t.start()
    return t


def test_ctrl_c_while_stepping(hfdem):
    sim = hfdem.load_case(SMALL)
    sigint_after(0.5)
    with pytest.raises(KeyboardInterrupt):
        sim.step(10**9)  # ~hours: only the signal ends it
    n = sim.step_count
    assert 0 < n < 10**9
    assert np.all(np.isfinite(sim.particles.x))
    # The simulation goes on, one step at a time, from the step it stopped at.
    assert sim.step(3) == 3 and sim.step_count == n + 3


def test_ctrl_c_in_hfdem_run(hfdem, tmp_path):
    case = yaml.safe_load(SMALL.read_text())
    case["time"] = {"steps": 10**8}
    path = tmp_path / "long.yaml"
    path.write_text(yaml.safe_dump(case))
    sigint_after(1.0)
    with pytest.raises(KeyboardInterrupt):
        hfdem.run(path, tmp_path / "out", quiet=True)
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["stop_reason"] == "interrupted"
    cks = list((tmp_path / "out" / "checkpoints").glob("step_*.chk"))
    assert len(cks) == 1 and int(cks[0].stem[5:]) == summary["steps"]
    # Python's own SIGINT handler is back at the C level (hfdem.run's is
    # one-shot: without the restore this SIGINT would kill the process).
    sim = hfdem.load_case(SMALL)
    sigint_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        sim.step(10**9)
    # The next run in the same process is not stopped by the last one's signal.
    try:
        rc = hfdem.run(SMALL, tmp_path / "next", quiet=True)
    except KeyboardInterrupt:
        pytest.fail("the next hfdem.run was stopped by the last run's signal")
    assert rc == 0
    assert json.loads((tmp_path / "next" / "summary.json").read_text())["steps"] == 50


def test_gil_is_released_while_stepping(hfdem):
    """Another Python thread runs while the engine steps. Without the release
    it would run only between the ~50 ms chunks of step(): a median gap of
    about 50 ms between its ticks; with it, ~1 ms sleeps (a few ms on a busy machine)."""
    import time
    sim = hfdem.load_case(SMALL)
    stamps, stop = [], threading.Event()

    def tick():
        while not stop.is_set():
            stamps.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=tick)
    t.start()
    sim.step(20000)  # about half a second
    stop.set()
    t.join()
    gaps = np.diff(stamps)
    assert len(stamps) >= 30
    assert np.median(gaps) < 0.02, (len(stamps), np.median(gaps))
