"""Shared helpers of the Python tests: where the sources, cases and the hfdem binary are."""
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("HFDEM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
HERE = pathlib.Path(__file__).resolve().parent
HFDEM_BIN = os.environ.get("HFDEM_BIN", str(SOURCE / "build/release/hfdem"))
SMALL = SOURCE / "tests/cli/valid_small.yaml"          # 48 discs, 50 steps, DEM only
COUPLED = SOURCE / "tests/cli/coupled_small.yaml"      # 224 discs, network flow, 60 steps
LATTICE = SOURCE / "tests/cli/lattice_small.yaml"      # lattice flow
UNIAXIAL = HERE / "uniaxial_small.yaml"                # 112 discs, uniaxial test, 1200 steps


def cli(*args, check=True):
    """Runs the hfdem binary; returns the CompletedProcess."""
    r = subprocess.run([HFDEM_BIN, *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError("hfdem %s: exit %d\n%s%s" % (" ".join(map(str, args)), r.returncode, r.stdout, r.stderr))
    return r


@pytest.fixture
def hfdem():
    import hfdem as module
    return module
