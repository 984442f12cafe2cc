"""Shared helpers of the binding tests: the shipped examples and data, and the built CLI (run in
the same unprivileged process as the tests: python/tests/unprivileged.sh)."""
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(os.environ.get("CONTACTO_EXAMPLES_DIR", Path(__file__).resolve().parents[2] / "examples"))
DATA = Path(os.environ.get("CONTACTO_DATA_DIR", Path(__file__).resolve().parents[2] / "data"))


def example(name):
    return str(EXAMPLES / (name + ".yaml"))


def robot_file(robot, file):
    return str(DATA / "robots" / robot / file)


@pytest.fixture
def cli():
    """Runs the built `contacto` binary; returns the CompletedProcess (text mode)."""
    path = os.environ.get("CONTACTO_CLI")
    if not path:
        pytest.skip("the contacto CLI is not built (CONTACTO_CLI unset)")

    def run(*args):
        return subprocess.run([path, *map(str, args)], capture_output=True, text=True)

    return run


TIMINGS = {"solve_time_s", "setup_time_s", "time_s", "motion_time_s", "wall_time_s", "cpu_time_s"}


def without_timings(x):
    if isinstance(x, dict):
        return {k: without_timings(v) for k, v in x.items() if k not in TIMINGS and not k.endswith("_time_s")}
    if isinstance(x, list):
        return [without_timings(v) for v in x]
    return x


def csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
