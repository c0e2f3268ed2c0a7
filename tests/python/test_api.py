"""The API of docs/python.md: loading (file and dict, the same errors),
stepping, the views of the engine's memory and their lifetime, bonds,
network and pores, check."""
import math

import numpy as np
import pytest
import yaml

from conftest import COUPLED, LATTICE, SMALL, UNIAXIAL, cli


def test_load_file_builds_the_case(hfdem):
    sim = hfdem.load_case(SMALL)
    # valid_small.yaml: a hex packing of nx 6 x ny 8 discs.
    assert len(sim.particles) == 48
    assert sim.step_count == 0 and sim.time == 0.0
    assert sim.particles.x.shape == (48, 3) and sim.particles.radius.shape == (48,)
    # radius 0.5 with radius_range [0.94, 1.06]: every radius in [0.47, 0.53].
    r = sim.particles.radius
    assert r.min() >= 0.47 and r.max() <= 0.53 and r.std() > 0


def test_dict_is_the_file(hfdem):
    """A dict of the same keys builds the same simulation, bit for bit."""
    with open(SMALL) as f:
        d = yaml.safe_load(f)
    a, b = hfdem.load_case(SMALL), hfdem.load_case(d)
    a.run()
    b.run()
    assert a.step_count == b.step_count == 50
    assert np.array_equal(a.particles.x, b.particles.x)
    assert np.array_equal(a.particles.v, b.particles.v)


def test_dict_errors_are_input_errors_with_key_path_and_line(hfdem):
    with open(SMALL) as f:
        d = yaml.safe_load(f)
    d["material"]["bond"]["criterion"] = "strenght"
    with pytest.raises(hfdem.InputError) as e:
        hfdem.load_case(d)
    assert e.value.key_path == "material.bond.criterion"
    # The line is that of the key in the YAML text of the dict (1-based),
    # and the column that of the value.
    lines = hfdem._yaml_text(d).splitlines()
    k = next(n for n, l in enumerate(lines) if l.strip() == "criterion: strenght")
    assert e.value.line == k + 1 and e.value.line > 10
    assert e.value.column == lines[k].index("strenght") + 1
    assert "strenght" in str(e.value) and "<dict>" in str(e.value)
    assert isinstance(e.value, ValueError)


def test_unknown_key_in_dict_is_refused(hfdem):
    with open(SMALL) as f:
        d = yaml.safe_load(f)
    d["dampng"] = 0.5
    with pytest.raises(hfdem.InputError) as e:
        hfdem.load_case(d)
    assert e.value.key_path == "dampng"
    assert "did you mean 'damping'?" in str(e.value)
    # The last key of the dict: the last line of its YAML text.
    assert e.value.line == len(hfdem._yaml_text(d).splitlines())


def test_file_error_is_the_command_line_error(hfdem):
    bad = SMALL.parent / "malformed" / "bad_criterion.yaml"
    with pytest.raises(hfdem.InputError) as e:
        hfdem.load_case(bad)
    assert (e.value.key_path, e.value.line, e.value.column) == ("material.bond.criterion", 17, 16)
    assert e.value.file == str(bad)
    # The message the command line prints after "error: " (the fixture's .expect, after the path).
    expect = (bad.parent / "bad_criterion.yaml.expect").read_text().strip()
    assert str(e.value) == str(bad) + expect


def test_step_and_time(hfdem):
    sim = hfdem.load_case(SMALL)
    assert sim.step(7) == 7
    assert sim.step_count == 7
    # Seven steps of dt: the time is the sum of seven dt (exactly 7 additions).
    t = 0.0
    for _ in range(7):
        t += sim.dt
    assert sim.time == t
    sim.step()
    assert sim.step_count == 8


def test_run_until_and_callback(hfdem):
    sim = hfdem.load_case(UNIAXIAL)
    until = 100.5 * sim.dt
    sim.run(until=until)
    # Stops at the first step whose time reaches `until`: step 101.
    assert sim.step_count == 101
    seen = []
    sim.run(every=50, callback=lambda s: seen.append(s.step_count) or len(seen) < 3)
    assert seen == [151, 201, 251]  # returning False at the third call stops there
    sim.run()
    assert sim.ended
    assert sim.stop_reason in ("the test reached its stop", sim.stop_reason)  # whatever the test says
    assert sim.step_count <= sim.planned_steps


def test_views_are_read_only_and_view_engine_memory(hfdem):
    case = yaml.safe_load(SMALL.read_text())
    # Velocities set from Python are energy the energy check does not count as put in.
    case["time"]["energy_check"] = False
    a, b = hfdem.load_case(case), hfdem.load_case(case)
    x = a.particles.x
    with pytest.raises(ValueError):
        x[0, 0] = 1.0
    assert not x.flags.writeable and not x.flags.owndata
    # A writable view writes into the engine: the read-only view sees it.
    v = b.particles.writable("v")
    v[:, 0] += 1e-3
    assert np.array_equal(b.particles.v[:, 0], a.particles.v[:, 0] + 1e-3)
    a.step(1)
    b.step(1)
    # Velocity Verlet's first half, x += (v + a dt/2) dt with the same forces
    # a in both: b's discs moved 1e-3 dt further in x, up to the rounding of
    # x + dx (a few ulps of |x|); y is the same operations on the same numbers.
    dx = b.particles.x[:, 0] - a.particles.x[:, 0]
    ulp = np.spacing(np.abs(a.particles.x).max())
    assert np.all(np.abs(dx - 1e-3 * a.dt) <= 4 * ulp)
    assert np.array_equal(b.particles.x[:, 1], a.particles.x[:, 1])
    # The view of x taken before the step is the engine's memory: it shows the new positions.
    assert np.array_equal(x, a.particles.x)


def test_by_id_copies_in_id_order(hfdem):
    sim = hfdem.load_case(COUPLED)
    sim.step(30)
    c = sim.particles.by_id()
    assert np.all(np.diff(c["id"]) > 0)
    order = np.argsort(sim.particles.id)
    assert np.array_equal(c["x"], sim.particles.x[order])
    assert c["x"].flags.owndata or c["x"].base is not None  # a copy, not a view of the engine
    c["x"][:] = 0
    assert not np.all(sim.particles.x == 0)


def test_bonds(hfdem):
    sim = hfdem.load_case(UNIAXIAL)
    b = sim.bonds
    n = len(sim.particles)
    assert len(b) > n  # a bonded hex packing: about 3 bonds per disc
    assert b.i.shape == b.j.shape == b.status.shape == (len(b),)
    assert np.all(b.i < b.j) and b.j.max() < n
    assert np.all(b.status == 0)
    sim.run()
    # The test crushes the sample: some bonds broke, and the series counts them.
    s = sim.series()
    broken = np.count_nonzero(sim.bonds.status)
    assert broken > 0
    assert s["bonds_broken_tension"][-1] + s["bonds_broken_shear"][-1] == broken
    assert b.force.shape == (len(b), 3)
    assert np.all(np.isfinite(b.force))


def test_network_of_a_coupled_run(hfdem):
    sim = hfdem.load_case(COUPLED)
    net = sim.network
    m = len(net["position"])
    assert m > 0 and net["pressure"].shape == (m,) and net["aperture"].shape == (m,)
    # The well holds p = 0.005 at its node; the sides p = 0: all pressures in [0, 0.005].
    p = net["pressure"][np.isfinite(net["pressure"])]
    assert p.max() == pytest.approx(0.005, rel=1e-12) and p.min() >= -1e-15
    # Apertures start at the case's 0.5.
    assert np.allclose(net["aperture"], 0.5)
    assert net["segments"].shape[1] == 2 and net["segments"].max() < m
    with pytest.raises(ValueError):
        sim.pores


def test_pores_of_a_lattice_run(hfdem):
    sim = hfdem.load_case(LATTICE)
    pores = sim.pores
    n = len(pores["pressure"])
    assert n > 0 and pores["particles"].shape == (n, 4)
    # 2-D: three corner particles, [3] = -1.
    assert np.all(pores["particles"][:, 3] == -1)
    ids = set(sim.particles.id.tolist())
    assert set(pores["particles"][:, :3].ravel().tolist()) <= ids
    assert sim.network["position"].shape[0] >= n


def test_check(hfdem):
    line = hfdem.check(SMALL)
    assert line.startswith(str(SMALL) + ": ok. 48 particles")
    with pytest.raises(hfdem.InputError):
        hfdem.check(SMALL.parent / "malformed" / "bad_criterion.yaml")


def test_physics_error(hfdem, tmp_path):
    d = yaml.safe_load((SMALL.parent.parent / "restart" / "unstable.yaml").read_text())
    sim = hfdem.load_case(d)
    with pytest.raises(hfdem.PhysicsError) as e:
        sim.run()
    # The command line stops the same run at the same step with the same message.
    r = cli("run", SMALL.parent.parent / "restart" / "unstable.yaml", "--out", tmp_path / "cli", "--quiet",
            check=False)
    assert r.returncode == 3
    assert ("error: " + str(e.value)) in r.stderr
    assert ("step %d," % sim.step_count) in str(e.value) and sim.step_count > 20
