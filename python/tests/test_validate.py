"""validate() against `pathwarp validate`: the same validation.json, the same options."""
import json
import os

import pytest

import pathwarp
from conftest import DOCK, run_cli

SAMPLES = 6


@pytest.fixture(scope="module")
def dock_plan_file(tmp_path_factory):
    """The dock plan, saved (validate() takes a Plan or a plan.json path)."""
    folder = tmp_path_factory.mktemp("dock")
    plan = pathwarp.plan(pathwarp.Scenario.load(DOCK))
    assert plan.converged
    path = str(folder / "plan.json")
    plan.save(path)
    return path


def test_validate_equals_the_command_line(tmp_path, dock_plan_file):
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    code, out, err = run_cli("validate", dock_plan_file, "--samples", str(SAMPLES), "--seed", "7",
                             "-j", "2", "-o", str(cli_dir), "--no-figures")
    assert code in (0, 2), err
    cli = json.loads((cli_dir / "validation.json").read_text())

    v = pathwarp.validate(dock_plan_file, samples=SAMPLES, seed=7, jobs=2, output=py_dir,
                          figures=False)
    assert isinstance(v, pathwarp.Validation)
    # validation.json holds no timings: the same inputs give the same object
    assert v.to_dict() == cli
    assert (py_dir / "validation.json").read_text() == (cli_dir / "validation.json").read_text()
    assert (py_dir / "validation_traces.csv").is_file()
    assert not (py_dir / "validation_histograms.png").exists()  # figures=False
    # the fields as attributes
    assert v.format == "pathwarp-validation/1"
    assert v.samples == SAMPLES and v.evaluated == SAMPLES and len(v.results) == SAMPLES
    assert v.seed == 7
    assert 0 <= v.successes <= SAMPLES
    assert v.success_probability == pytest.approx(v.successes / SAMPLES)
    lo, hi = v.success_interval_95
    assert lo <= v.success_probability <= hi
    assert v.passed == (v.success_probability >= v.min_success)
    assert v.percentiles.max_position_error_m.max >= v.percentiles.max_position_error_m.p50
    assert [r.index for r in v.results] == list(range(SAMPLES))
    assert (code == 0) == v.passed  # the command's exit code says the same


def test_validate_a_plan_object_writes_nothing_by_default(tmp_path, dock_plan_file):
    plan = pathwarp.Plan.load(dock_plan_file)
    before = sorted(os.listdir(os.path.dirname(dock_plan_file)))
    v = pathwarp.validate(plan, samples=2, seed=7)
    assert sorted(os.listdir(os.path.dirname(dock_plan_file))) == before
    # sample i depends on (seed, i) only: the first two samples of the run of six
    six = pathwarp.validate(plan, samples=SAMPLES, seed=7, jobs=2)
    assert v.results[0].to_dict() == six.results[0].to_dict()
    assert v.results[1].to_dict() == six.results[1].to_dict()
    # the scenario's defaults: validation.seed 1
    assert pathwarp.validate(plan, samples=1).seed == 1


def test_validate_shards_and_figures(tmp_path, dock_plan_file):
    whole = pathwarp.validate(dock_plan_file, samples=4, seed=3)
    first = pathwarp.validate(dock_plan_file, samples=4, seed=3, shard="1/2", output=tmp_path)
    assert first.shard.to_dict() == {"index": 1, "count": 2}
    assert [r.index for r in first.results] == [0, 1]
    assert first.results[1].to_dict() == whole.results[1].to_dict()
    assert (tmp_path / "validation_histograms.png").is_file()
    assert (tmp_path / "validation_traces.png").is_file()


def test_validate_bad_input_is_a_value_error(dock_plan_file, tmp_path):
    for kwargs, message in [
        ({"samples": 0}, "samples: expected an integer from 1 to 100000000, got 0"),
        ({"samples": 2.5}, "samples: expected an integer"),
        ({"jobs": 0}, "jobs: expected an integer from 1 to 1024, got 0"),
        ({"seed": -3}, "seed: expected an integer >= 0, got -3"),
        ({"shard": "5/4"}, "5/4"),
        ({"shard": "0/4"}, "0/4"),
    ]:
        with pytest.raises(ValueError, match=message.replace("(", r"\(")):
            pathwarp.validate(dock_plan_file, **{"samples": 2, **kwargs})
    with pytest.raises(ValueError, match="(?i)no such file"):
        pathwarp.validate(str(tmp_path / "missing.json"))
    with pytest.raises(ValueError, match="(?i)no such file"):
        pathwarp.validate(dock_plan_file, scenario=str(tmp_path / "missing.yaml"))
    with pytest.raises(TypeError):
        pathwarp.validate(42)


def test_validate_of_a_plan_for_another_vehicle_is_a_value_error(dock_plan_file):
    car = pathwarp.Scenario.load(os.path.join(os.path.dirname(DOCK), "car-parallel-park.yaml"))
    with pytest.raises(ValueError):
        pathwarp.validate(dock_plan_file, samples=1, scenario=car)
