"""hfdem from Python: load a case, step it, look at the particles, write outputs.

A thin face over hfdem's C++ API (the one the command line uses), so a run
driven from here is bit for bit the run of ``hfdem run``. The API is documented
in docs/python.md; in short::

    import hfdem
    sim = hfdem.load_case("cases/uniaxial.yaml")     # or a dict
    sim.run()                                         # to the end of the case's run
    x = sim.particles.x                               # (n, 3) view of the engine's positions
    hfdem.run("cases/brazilian.yaml", "runs/b")       # as `hfdem run ... --out runs/b`
"""
import os as _os

from . import _hfdem
from ._hfdem import InputError, PhysicsError

__version__ = _hfdem.__version__
__all__ = ["load_case", "restart", "run", "check", "flow", "set_threads", "Simulation", "InputError",
           "PhysicsError", "__version__"]


def _yaml_text(case):
    """A dict as YAML text (keys in their order: the lines of errors refer to this text)."""
    import yaml  # Debian's python3-yaml

    class _Dumper(yaml.SafeDumper):
        pass

    _Dumper.add_representer(tuple, lambda d, t: d.represent_list(list(t)))
    return yaml.dump(case, Dumper=_Dumper, sort_keys=False, default_flow_style=False)


def _core(case):
    if isinstance(case, dict):
        text = _yaml_text(case)
        return _hfdem.Core.from_text(text, "<dict>"), text
    if isinstance(case, (str, _os.PathLike)):
        return _hfdem.Core.from_file(_os.fspath(case)), None
    raise TypeError("a case is a path to a YAML file or a dict, not %s" % type(case).__name__)


class Particles:
    """The particles of a Simulation, as NumPy views of the engine's memory.

    Each array is in the engine's memory order (see ``id``), read-only, and
    valid until the next step or anything that may reorder particles (the
    neighbour search may); take ``by_id()`` or ``.copy()`` to keep values.
    ``writable(name)`` gives a writable view, for prescribing motion between steps.
    """

    def __init__(self, core):
        self._core = core

    def __len__(self):
        return self._core.particle_count()

    x = property(lambda self: self._core.particle_array("x"), doc="positions, (n, 3)")
    v = property(lambda self: self._core.particle_array("v"), doc="velocities, (n, 3)")
    w = property(lambda self: self._core.particle_array("w"), doc="angular velocities, (n, 3)")
    force = property(lambda self: self._core.particle_array("force"), doc="resultant forces of the last step, (n, 3)")
    moment = property(lambda self: self._core.particle_array("moment"), doc="resultant moments, (n, 3)")
    radius = property(lambda self: self._core.particle_array("radius"), doc="radii, (n,)")
    mass = property(lambda self: self._core.particle_array("mass"), doc="masses, (n,)")
    id = property(lambda self: self._core.particle_array("id"), doc="stable particle ids, (n,) int64")
    fixed = property(lambda self: self._core.particle_array("fixed"), doc="FixFlags per particle, (n,) uint8")

    def writable(self, name):
        """A writable view of one array: 'x', 'v', 'w', 'force', 'moment', 'f_ext', 'x0', 'radius',
        'mass', 'fixed' (uint8 flags: 1 translation, 2 rotation, 3 both; a fixed particle keeps its velocity)."""
        return self._core.particle_array(name, True)

    def by_id(self):
        """Copies of every array, ordered by particle id: a dict name -> array."""
        import numpy as np
        order = np.argsort(self.id, kind="stable")
        names = ("id", "x", "v", "w", "force", "moment", "radius", "mass")
        return {n: self._core.particle_array(n)[order].copy() for n in names}


class Bonds:
    """The bonds: ``i``, ``j`` (particle indices of the current memory order),
    ``status`` (0 intact, 1 broken in tension, 2 broken in shear), ``force``
    (the bond's force on particle j), ``moment_i``, ``moment_j``. Read-only
    views with the lifetime of the particle views."""

    def __init__(self, core):
        self._core = core

    def __len__(self):
        return self._core.bond_count()

    i = property(lambda self: self._core.bond_array("i"))
    j = property(lambda self: self._core.bond_array("j"))
    status = property(lambda self: self._core.bond_array("status"))
    force = property(lambda self: self._core.bond_array("force"))
    moment_i = property(lambda self: self._core.bond_array("moment_i"))
    moment_j = property(lambda self: self._core.bond_array("moment_j"))


class Simulation:
    """A case built as ``hfdem run`` builds it, and its run loop. Made by
    :func:`load_case` or :func:`restart`."""

    def __init__(self, core, text=None):
        self._core = core
        self._text = text
        self.particles = Particles(core)
        self.bonds = Bonds(core)

    # -- stepping -------------------------------------------------------------
    def step(self, n=1):
        """n steps of the run loop (the case's loads, loading test, series
        rows and snapshots as in ``hfdem run``), also past the end of the
        planned run. Returns the steps taken. Ctrl-C: KeyboardInterrupt at a step boundary."""
        return self._core.step(int(n))

    def run(self, until=None, every=None, callback=None):
        """Runs to the end of the case's run (its steps, end time or the
        loading test's stop), or until ``sim.time >= until``. With
        ``callback``, calls ``callback(sim)`` every ``every`` steps (default:
        the series interval); a callback that returns False stops the run.
        Returns the steps taken."""
        t = float("nan") if until is None else float(until)
        if callback is None:
            return self._core.run(t, 0)
        every = int(every) if every else max(1, self._series_interval())
        taken = 0
        while True:
            k = self._core.run(t, every)
            taken += k
            if k == 0:
                break
            if callback(self) is False or k < every:
                break
        return taken

    def _series_interval(self):
        rows = self._core.series_rows()
        if len(rows) >= 2:
            return int(rows[1][0] - rows[0][0])
        return max(1, self.planned_steps // 200)

    # -- observing --------------------------------------------------------------
    time = property(lambda self: self._core.time, doc="simulated time")
    step_count = property(lambda self: self._core.step_count, doc="steps done")
    dt = property(lambda self: self._core.dt, doc="time step")
    ended = property(lambda self: self._core.ended, doc="the case's run has reached its end")
    planned_steps = property(lambda self: self._core.planned_steps, doc="steps of the case's run")
    stop_reason = property(lambda self: self._core.stop_reason)
    name = property(lambda self: self._core.name, doc="the case's name")
    units = property(lambda self: self._core.units)
    warnings = property(lambda self: list(self._core.warnings))

    def series(self):
        """The series so far (the rows of series.csv): a dict column name -> array (copies)."""
        rows = self._core.series_rows()
        return {name: rows[:, k].copy() for k, (name, _) in enumerate(self._core.series_columns())}

    def series_units(self):
        return dict(self._core.series_columns())

    @property
    def network(self):
        """Coupled and lattice-flow runs: the flow network's nodes ('position',
        'pressure', 'aperture') and 'segments' (node pairs), 'segment_aperture'. Copies."""
        return self._core.network()

    @property
    def pores(self):
        """Lattice-flow runs: the pores ('particles': ids of their corner
        particles, -1 for none; 'pressure'; 'wet'). Copies."""
        return self._core.pores()

    def __repr__(self):
        return "<hfdem.Simulation %r: %s, step %d, t = %g>" % (self.name, self._core.describe, self.step_count,
                                                                 self.time)

    # -- outputs ----------------------------------------------------------------
    def write_outputs(self, dir=None, force=False):
        """Writes the run's outputs. Without dir (or dir = the ``out`` of
        load_case): the end of ``hfdem run``'s outputs there. Otherwise a new
        run folder: series.csv of every row so far, case.resolved.yaml, a
        snapshot of the current state, summary.json."""
        if dir is None:
            if self._out is None:
                raise ValueError("write_outputs needs a folder (this simulation has no 'out')")
            dir = self._out
        self._core.write_outputs(_os.fspath(dir), bool(force))

    def checkpoint(self, path):
        """Writes a checkpoint of the current state (`hfdem run CASE --restart` and
        :func:`restart` read it)."""
        self._core.checkpoint(_os.fspath(path))

    _out = None


def load_case(case, out=None, force=False):
    """A Simulation of a case file (path) or a dict (validated like a file:
    the same errors, as hfdem.InputError with key_path and line, the line
    in the YAML text of the dict). With ``out``, the run writes what
    ``hfdem run --out OUT`` writes (series.csv while it runs, VTK snapshots,
    checkpoints; summary.json at write_outputs())."""
    core, text = _core(case)
    sim = Simulation(core, text)
    if out is not None:
        core.open_outputs(_os.fspath(out), bool(force))
        sim._out = _os.fspath(out)
    core.series_columns()  # starts the run loop: the initial series row (and snapshot, with out)
    return sim


def restart(checkpoint, case, out=None):
    """A Simulation continued from a checkpoint of ``case`` (the same case file
    or dict): bit for bit the uninterrupted run. With ``out``, its outputs
    continue there as with ``hfdem run CASE --restart CHECKPOINT --out OUT``."""
    core, text = _core(case)
    core.restart_from(_os.fspath(checkpoint), "" if out is None else _os.fspath(out))
    core.series_columns()  # starts the run loop, which loads the checkpoint (before any view is taken)
    sim = Simulation(core, text)
    if out is not None:
        sim._out = _os.fspath(out)
    return sim


def _path_of(case, out):
    if isinstance(case, dict):
        raise TypeError("hfdem.run and hfdem.check take a case file; for a dict use load_case(case, out).run()")
    return _os.fspath(case)


def run(case, out=None, force=False, quiet=False, restart=None):
    """As ``hfdem run CASE [--out OUT] [--force] [--quiet] [--restart CHECKPOINT]``:
    the same code, outputs and messages. Returns 0 (done) or 3 (unphysical,
    outputs kept); raises InputError for bad input and KeyboardInterrupt after
    Ctrl-C (a checkpoint is written first, as on the command line)."""
    rc, sig = _hfdem.run_command(_path_of(case, out), "" if out is None else _os.fspath(out), bool(force),
                                 bool(quiet), "" if restart is None else _os.fspath(restart))
    if rc >= 128 and sig:
        raise KeyboardInterrupt("hfdem run stopped by signal %d (a checkpoint was written)" % sig)
    return rc


def check(case):
    """As ``hfdem check CASE``: validates and builds the case; returns the report line."""
    return _hfdem.check_report(_path_of(case, None))


def flow(case, out, force=False):
    """As ``hfdem flow CASE --out OUT``: returns 0, or 1 when the solver did not converge."""
    return _hfdem.flow_command(_path_of(case, out), _os.fspath(out), bool(force))


def set_threads(n):
    """Threads of the parallel loops (as --threads); results do not depend on it."""
    _hfdem.set_threads(int(n))
