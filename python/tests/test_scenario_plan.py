"""Scenario.load / from_dict, plan(), Plan.save/load, and ValueError messages against the CLI."""
import copy
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import pathwarp
from conftest import CAR, DOCK, PATHWARP_BIN, run_cli


def test_load_reads_the_file():
    s = pathwarp.Scenario.load(CAR)
    assert s.name == "car-parallel-park"
    assert s.units == "m"
    assert s.state_names == ["x", "y", "steering", "heading"]
    assert s.input_names == ["speed", "steering_rate"]
    assert s.num_trailers == 0
    np.testing.assert_allclose(s.goal, [0, 2.2, 0, 0])
    d = pathwarp.Scenario.load(DOCK)
    assert d.num_trailers == 1
    assert d.state_names[-1] == "trailer1_heading"
    assert d.start.shape == (5,)


def test_plan_has_numpy_arrays_and_the_solver_summary():
    s = pathwarp.Scenario.load(CAR)
    p = pathwarp.plan(s)
    assert p.status == "converged" and p.converged
    assert p.iterations >= 1
    n, m, k = len(s.state_names), len(s.input_names), s.harmonics
    assert isinstance(p.t, np.ndarray) and p.t.dtype == np.float64
    assert p.t.shape == (s.path_points,)
    assert p.states.shape == (s.path_points, n)
    assert p.inputs.shape == (s.path_points, m)
    assert p.coefficients.shape == (m, 2 * k + 1)
    assert p.t[0] == 0 and p.t[-1] == 1
    np.testing.assert_allclose(p.states[0], s.start, atol=1e-9)
    assert np.max(np.abs(p.states[-1] - s.goal)) <= 0.01
    assert p.end_point_error <= 0.01
    assert [h["iteration"] for h in p.history] == list(range(p.iterations + 1))
    assert p.history[-1]["end_point_error"] == pytest.approx(p.end_point_error)
    assert p.scenario == "car-parallel-park"
    assert os.path.samefile(p.scenario_file, CAR)


def test_plan_optimize_runs_the_optimization_as_the_command_line_does(tmp_path):
    s = pathwarp.Scenario.load(CAR)
    plain = json.loads(pathwarp.plan(s).to_json())
    assert "optimization" not in plain and "cost" not in plain
    p = json.loads(pathwarp.plan(s, optimize=True).to_json())
    assert p["status"] == "converged"
    assert p["cost"]["after"] <= p["cost"]["before"]
    assert p["optimization"]["after"]["cost"] == p["cost"]["after"]
    code, _, err = run_cli("plan", CAR, "--optimize", "-o", str(tmp_path))
    assert code == 0, err
    cli = json.loads((tmp_path / "plan.json").read_text())
    # the same feasibility-only plan and the same objective's terms on it
    assert cli["optimization"]["feasible_coefficients"] == p["optimization"]["feasible_coefficients"]
    assert cli["optimization"]["before"] == p["optimization"]["before"]
    # the scenario object itself is not changed: a plain plan again has no stage
    assert "optimization" not in json.loads(pathwarp.plan(s).to_json())
    with pytest.raises(TypeError, match="optimize"):
        pathwarp.plan(s, optimize="yes")
    with pytest.raises(TypeError, match="optimize"):
        pathwarp.plan(s, optimize=1)
    # numpy's booleans are flags too (e.g. a mask element)
    flagged = json.loads(pathwarp.plan(s, optimize=np.bool_(True)).to_json())
    assert flagged["cost"]["before"] == p["cost"]["before"]
    assert "cost" not in json.loads(pathwarp.plan(s, optimize=np.False_).to_json())


def test_plan_equals_the_command_line_plan(tmp_path):
    code, _, err = run_cli("plan", CAR, "-o", str(tmp_path))
    assert code == 0, err
    cli = pathwarp.Plan.load(str(tmp_path / "plan.json"))
    p = pathwarp.plan(pathwarp.Scenario.load(CAR))
    np.testing.assert_array_equal(p.coefficients, cli.coefficients)
    np.testing.assert_array_equal(p.states, cli.states)
    assert p.iterations == cli.iterations
    plan_json = json.loads((tmp_path / "plan.json").read_text())
    assert p.seed == plan_json.get("seed", "")
    assert p.search == plan_json.get("search")
    assert [s["seed"] for s in p.seeds] == [s["seed"] for s in plan_json.get("seeds", [])]


def test_save_and_load_round_trip(tmp_path):
    p = pathwarp.plan(pathwarp.Scenario.load(CAR))
    path = tmp_path / "sub" / "plan.json"
    p.save(str(path))
    q = pathwarp.Plan.load(str(path))
    for name in ("t", "states", "inputs", "coefficients"):
        np.testing.assert_array_equal(getattr(p, name), getattr(q, name))
    assert (q.status, q.iterations, q.state_names) == (p.status, p.iterations, p.state_names)
    assert json.loads(path.read_text())["format"] == "pathwarp-plan/1"
    p.save_csv(str(tmp_path / "plan.csv"))
    header = (tmp_path / "plan.csv").read_text().splitlines()[0]
    assert header == "t,x,y,steering,heading,speed,steering_rate"


def test_from_dict_equals_the_file(car_dict):
    a = pathwarp.plan(pathwarp.Scenario.load(CAR))
    s = pathwarp.Scenario.from_dict(car_dict)
    assert s.name == "car-parallel-park"
    b = pathwarp.plan(s)
    np.testing.assert_array_equal(a.coefficients, b.coefficients)


def test_from_dict_accepts_numpy_numbers(car_dict):
    d = copy.deepcopy(car_dict)
    d["goal"]["y"] = np.float64(2.0)
    d["planner"]["harmonics"] = np.int64(8)
    s = pathwarp.Scenario.from_dict(d)
    assert s.harmonics == 8
    assert s.goal[1] == 2.0


def write_bad_scenario(tmp_path, car_dict):
    d = copy.deepcopy(car_dict)
    d["vehicle"]["tractor"]["wheelbase"] = -3
    path = tmp_path / "bad.yaml"
    import yaml
    path.write_text(yaml.safe_dump(d, sort_keys=False))
    return path, d


def test_bad_file_raises_the_command_line_message(tmp_path, car_dict):
    path, _ = write_bad_scenario(tmp_path, car_dict)
    code, _, err = run_cli("plan", str(path), "-o", str(tmp_path / "out"))
    assert code == 1
    cli_line = err.strip()
    assert "\n" not in cli_line and "vehicle.tractor.wheelbase" in cli_line
    with pytest.raises(ValueError) as e:
        pathwarp.Scenario.load(str(path))
    assert str(e.value) == cli_line


def test_bad_dict_names_the_key(tmp_path, car_dict):
    _, d = write_bad_scenario(tmp_path, car_dict)
    with pytest.raises(ValueError, match=r"^<dict>: vehicle\.tractor\.wheelbase: expected a "
                                         r"positive number, got -3$"):
        pathwarp.Scenario.from_dict(d)
    d = copy.deepcopy(car_dict)
    d["planner"]["harmonix"] = 3
    with pytest.raises(ValueError, match=r"^my.yaml: planner.*harmonix"):
        pathwarp.Scenario.from_dict(d, path="my.yaml")
    d = copy.deepcopy(car_dict)
    d["goal"]["x"] = float("nan")
    with pytest.raises(ValueError, match="finite"):
        pathwarp.Scenario.from_dict(d)
    with pytest.raises(ValueError, match="mapping"):
        pathwarp.Scenario.from_dict([1, 2])


def test_missing_and_bad_plan_files(tmp_path):
    missing = str(tmp_path / "none.json")
    code, _, err = run_cli("replay", missing)
    assert code == 1
    with pytest.raises(ValueError) as e:
        pathwarp.Plan.load(missing)
    assert str(e.value) == err.strip()
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "pathwarp-plan/9"}')
    with pytest.raises(ValueError, match=r"bad\.json: format"):
        pathwarp.Plan.load(str(bad))


def test_imports_with_the_readme_line_alone(tmp_path):
    # README: export PYTHONPATH=$PWD/build/python; nothing else in the environment
    build = os.path.dirname(os.path.dirname(os.path.abspath(PATHWARP_BIN)))
    env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin"),
           "PYTHONPATH": os.path.join(build, "python")}
    code = ("import pathwarp, numpy; p = pathwarp.plan(pathwarp.Scenario.load(%r)); "
            "assert isinstance(p.states, numpy.ndarray); print(p.status)" % CAR)
    out = subprocess.run([sys.executable, "-c", code], env=env, cwd=tmp_path,
                         capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "converged"
