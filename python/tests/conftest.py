"""Shared paths for the pathwarp Python tests (run through CTest, label python:
PYTHONPATH=build/python, PATHWARP_SOURCE_DIR and PATHWARP_BIN set by CMake)."""
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("PATHWARP_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(__file__))))
PATHWARP_BIN = os.environ.get("PATHWARP_BIN", os.path.join(SOURCE_DIR, "build", "bin", "pathwarp"))
CAR = os.path.join(SOURCE_DIR, "scenarios", "car-parallel-park.yaml")
DOCK = os.path.join(SOURCE_DIR, "scenarios", "tt-dock-collision.yaml")


def run_cli(*args):
    """Runs the pathwarp program; returns (exit code, stdout, stderr)."""
    p = subprocess.run([PATHWARP_BIN, *args], capture_output=True, text=True, check=False)
    return p.returncode, p.stdout, p.stderr


@pytest.fixture
def car_dict():
    import yaml
    with open(CAR) as f:
        return yaml.safe_load(f)
