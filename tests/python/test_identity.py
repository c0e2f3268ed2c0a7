"""Bit-identity between the command line and Python: `hfdem run` and
hfdem.run write the same series.csv; a run stepped from Python (one step at
a time, with outputs) writes the same series.csv and ends in the same state;
a checkpoint written from Python restarts to the uninterrupted run."""
import numpy as np

from conftest import COUPLED, UNIAXIAL, cli


def series(d):
    return (d / "series.csv").read_bytes()


def test_cli_and_hfdem_run_write_the_same_series(hfdem, tmp_path):
    for case in (UNIAXIAL, COUPLED):
        cli("run", case, "--out", tmp_path / ("cli_" + case.stem), "--quiet")
        assert hfdem.run(case, tmp_path / ("py_" + case.stem), quiet=True) == 0
        a, b = series(tmp_path / ("cli_" + case.stem)), series(tmp_path / ("py_" + case.stem))
        assert a == b and a.count(b"\n") > 5
        vtk_cli = sorted(p.name for p in (tmp_path / ("cli_" + case.stem) / "vtk").iterdir())
        vtk_py = sorted(p.name for p in (tmp_path / ("py_" + case.stem) / "vtk").iterdir())
        assert vtk_cli == vtk_py
        for n in vtk_cli:
            assert (tmp_path / ("cli_" + case.stem) / "vtk" / n).read_bytes() == \
                   (tmp_path / ("py_" + case.stem) / "vtk" / n).read_bytes()


def test_python_stepped_run_is_the_cli_run(hfdem, tmp_path):
    for case in (UNIAXIAL, COUPLED):
        cli("run", case, "--out", tmp_path / "cli", "--quiet", "--force")
        sim = hfdem.load_case(case, out=tmp_path / "py", force=True)
        while not sim.ended:
            sim.step(1)
        sim.write_outputs()
        assert series(tmp_path / "cli") == series(tmp_path / "py"), case
        # The same final snapshot (full-precision positions of every particle).
        last = sorted((tmp_path / "cli" / "vtk").glob("particles_*.vtu"))[-1].name
        assert (tmp_path / "cli" / "vtk" / last).read_bytes() == (tmp_path / "py" / "vtk" / last).read_bytes()
        # And the in-memory series is the file's numbers.
        rows = np.loadtxt(tmp_path / "py" / "series.csv", delimiter=",", skiprows=1)
        s = sim.series()
        assert np.allclose(rows[:, 1], s["time"], rtol=1e-11, atol=0)  # series.csv prints 12 digits


def test_stepping_in_pieces_is_running_at_once(hfdem):
    a, b = hfdem.load_case(UNIAXIAL), hfdem.load_case(UNIAXIAL)
    a.run()
    while not b.ended:  # pieces of 37 steps (the last one shorter: step() goes on past the end)
        b.step(min(37, b.planned_steps - b.step_count))
    assert a.step_count == b.step_count
    for name in ("x", "v", "w", "force"):
        assert np.array_equal(getattr(a.particles, name), getattr(b.particles, name)), name
    assert np.array_equal(a.bonds.status, b.bonds.status)
    assert a.series().keys() == b.series().keys()
    for k, v in a.series().items():
        assert np.array_equal(v, b.series()[k]), k


def test_checkpoint_restart_is_the_uninterrupted_run(hfdem, tmp_path):
    full = hfdem.load_case(UNIAXIAL)
    full.run()
    half = hfdem.load_case(UNIAXIAL)
    half.step(333)
    half.checkpoint(tmp_path / "ck" / "step_333.chk")
    again = hfdem.restart(tmp_path / "ck" / "step_333.chk", UNIAXIAL)
    assert again.step_count == 333
    again.run()
    assert again.step_count == full.step_count
    assert np.array_equal(again.particles.x, full.particles.x)
    assert np.array_equal(again.particles.w, full.particles.w)
    # The command line restarts from the Python checkpoint to the same end:
    # its series rows after the checkpoint are those of the uninterrupted run.
    cli("run", UNIAXIAL, "--out", tmp_path / "full", "--quiet")
    cli("run", UNIAXIAL, "--restart", tmp_path / "ck" / "step_333.chk", "--out", tmp_path / "re", "--quiet")
    tail = lambda d: [r for r in series(d).splitlines()[1:] if int(float(r.split(b",")[0])) > 333]
    assert tail(tmp_path / "full") == tail(tmp_path / "re") and len(tail(tmp_path / "re")) > 10


def test_checkpoint_of_another_case_is_refused(hfdem, tmp_path):
    sim = hfdem.load_case(UNIAXIAL)
    sim.step(5)
    sim.checkpoint(tmp_path / "a.chk")
    import pytest
    with pytest.raises(hfdem.InputError):
        hfdem.restart(tmp_path / "a.chk", COUPLED)
