"""Shared fixtures: the command line beside the package, and the repository's scenarios."""

import csv
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

SOURCE_DIR = Path(os.environ.get("UAVPLAN_SOURCE_DIR", Path(__file__).resolve().parents[2]))
SCENARIOS = SOURCE_DIR / "scenarios"


@pytest.fixture(scope="session")
def cli():
    program = os.environ.get("UAVPLAN_CLI")
    assert program and Path(program).is_file(), "UAVPLAN_CLI must name the uavplan program (ctest sets it)"

    def run(*args, check=True):
        result = subprocess.run([program, *map(str, args)], capture_output=True, text=True)
        if check:
            assert result.returncode in (0, 4), result.stderr + result.stdout
        return result

    return run


def read_csv(path):
    """The columns of a CSV the program wrote, by name, as float arrays."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: np.array([float(r[i]) for r in body]) for i, name in enumerate(header)}


def read_json(path):
    with open(path) as f:
        return json.load(f)
