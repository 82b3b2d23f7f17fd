"""The scripts in examples/ run and print what they promise."""
import os
import subprocess
import sys

from conftest import SOURCE_DIR


def run_example(name, *args):
    p = subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "examples", name), *args],
                       capture_output=True, text=True, check=False, cwd=SOURCE_DIR,
                       env=dict(os.environ, MPLBACKEND="Agg"))
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_plan_and_plot(tmp_path):
    out = tmp_path / "plot.png"
    text = run_example("plan_and_plot.py", "scenarios/car-parallel-park.yaml", "-o", str(out))
    assert "car-parallel-park: converged" in text
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_sweep_tabulates_one_row_per_value():
    text = run_example("sweep.py", "0.5", "1", "-j", "2")
    lines = text.strip().splitlines()
    assert lines[0].split()[0] == "max_speed"
    assert len(lines) == 3
    assert lines[1].split()[0] == "0.50" and lines[2].split()[0] == "1.00"
    assert all("converged" in line and "feasible" in line for line in lines[1:])


def test_validate_prints_the_success_rate():
    text = run_example("validate.py", "scenarios/tt-dock-collision.yaml", "--samples", "3",
                       "-j", "2")
    lines = text.strip().splitlines()
    assert lines[0].startswith("tt-dock-collision: converged")
    assert "/3 samples feasible: success" in lines[1]
    assert "tracking error (m): p50" in lines[-1]
