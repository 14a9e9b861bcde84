"""Shared pieces of the binding's tests: the source tree, the `boomtab` tool
and its JSON, the shipped tables.

The package under test is the one on sys.path (make python-check puts
build/python first; an installed package works too).  $BOOMTAB names the
tool (default: build/boomtab of this tree)."""

import json
import os
import subprocess
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[2]
TABLES = SRC / "tables"
TOOL = os.environ.get("BOOMTAB") or str(SRC / "build" / "boomtab")
DEG = 57.295779513082320876798  # deg per rad, as the tool's


def tool_json(*args):
    """Runs `boomtab ARGS --json` and returns its JSON."""
    p = subprocess.run([TOOL, *map(str, args), "--json"], capture_output=True, text=True)
    assert p.returncode == 0, f"boomtab {' '.join(map(str, args))}: {p.stderr}"
    return json.loads(p.stdout)


def table_path(fuel):
    return TABLES / f"mms-like-f{fuel:.2f}.btab"


@pytest.fixture(scope="session")
def table():
    import boomtab
    return boomtab.Table.load(table_path(0.3))


@pytest.fixture(scope="session")
def fuel_tables():
    import boomtab
    return boomtab.load_tables(table_path(f / 10) for f in range(1, 11))
