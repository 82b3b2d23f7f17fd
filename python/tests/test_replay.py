"""replay(), render(), batch() and report() against the command line's outputs."""
import json
import os

import pytest

import pathwarp
from conftest import CAR, run_cli


@pytest.fixture(scope="module")
def car_plan():
    return pathwarp.plan(pathwarp.Scenario.load(CAR))


def test_replay_report_has_report_json_fields(car_plan):
    r = pathwarp.replay(car_plan)
    d = r.to_dict()
    assert d["format"] == "pathwarp-replay/1"
    assert r.feasible is True and r.verdict == "feasible"
    assert r.controller == "tracking"
    assert 0 < r.tracking.max_position_error_m < 0.05
    assert r.tracking.max_position_error_m == d["tracking"]["max_position_error_m"]
    assert r.slip.max_lateral_mps >= 0
    assert r.collisions.count == 0
    names = [c.name for c in r.checks]
    assert "max_position_error" in names and "collision" in names
    assert all(c.passed for c in r.checks)
    assert r.open_loop.max_position_error_m > 0
    with pytest.raises(AttributeError):
        r.no_such_field  # noqa: B018


def test_replay_equals_the_command_line_replay(tmp_path, car_plan):
    car_plan.save(str(tmp_path / "plan.json"))
    code, _, err = run_cli("replay", str(tmp_path / "plan.json"))
    assert code == 0, err
    cli = json.loads((tmp_path / "report.json").read_text())
    r = pathwarp.replay(pathwarp.Plan.load(str(tmp_path / "plan.json")))
    assert r.tracking.to_dict() == cli["tracking"]
    assert r.slip.max_lateral_mps == cli["slip"]["max_lateral_mps"]
    assert r.verdict == cli["verdict"]
    r.save(str(tmp_path / "py" / "report.json"))
    assert json.loads((tmp_path / "py" / "report.json").read_text())["verdict"] == r.verdict


def test_replay_options(car_plan):
    r = pathwarp.replay(car_plan, controller="open-loop", timestep=0.004, open_loop=False)
    assert r.controller == "open-loop"
    assert r.timestep_s == pytest.approx(0.004)
    assert "open_loop" not in r  # report.json has the block only with the comparison
    with pytest.raises(ValueError, match="controller"):
        pathwarp.replay(car_plan, controller="pid")
    with pytest.raises(ValueError, match="timestep"):
        pathwarp.replay(car_plan, timestep=-1)


def test_replay_of_a_plan_for_another_vehicle_is_a_value_error(car_plan):
    dock = pathwarp.Scenario.load(os.path.join(os.path.dirname(CAR), "tt-dock-free.yaml"))
    with pytest.raises(ValueError):
        pathwarp.replay(car_plan, scenario=dock)


def test_render_writes_a_video_and_stills(tmp_path, car_plan):
    video = tmp_path / "car.mp4"
    r = pathwarp.render(car_plan, video=str(video), size=(160, 120), fps=10, snapshots=[1.0])
    assert r.feasible
    data = video.read_bytes()
    assert len(data) > 1000 and data[4:8] == b"ftyp"
    assert (tmp_path / "car_final.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert any(p.name.startswith("car_t") for p in tmp_path.iterdir())
    with pytest.raises(ValueError, match="camera"):
        pathwarp.render(car_plan, video=str(tmp_path / "x.mp4"), camera="side", size=(160, 120))
    assert not (tmp_path / "x.mp4").exists()


def test_batch_optimize_runs_the_optimization_on_every_plan(tmp_path):
    plain = pathwarp.batch([CAR], jobs=1)
    assert "cost" not in plain["scenarios"][0]
    result = pathwarp.batch([CAR], jobs=1, optimize=True)
    cost = result["scenarios"][0]["cost"]
    # as pathwarp plan --optimize: the default weights, whose sum is the cost at the start
    # (up to the floors of terms that are near zero there)
    assert 1.0 < cost["before"] <= 1.75
    assert cost["after"] <= cost["before"]
    assert result["scenarios"][0]["verdict"] == "feasible"
    with pytest.raises(TypeError, match="optimize: expected True or False"):
        pathwarp.batch([CAR], optimize="yes")


def test_batch_and_report(tmp_path):
    out = tmp_path / "batch"
    result = pathwarp.batch([CAR], jobs=1, output=str(out))
    assert result["passed"] is True
    assert [row["scenario"] for row in result["scenarios"]] == ["car-parallel-park"]
    row = result["scenarios"][0]
    assert row["status"] == "converged" and row["verdict"] == "feasible"
    for name in ("plan.json", "path.png", "angles.svg", "report.json", "series.csv",
                 "replay_final.png"):
        assert (out / "car-parallel-park" / name).is_file(), name
    html = (out / "report.html").read_text()
    assert 'data-scenario="car-parallel-park"' in html
    os.remove(out / "report.html")
    assert pathwarp.report(str(out)) == str(out / "report.html")
    assert (out / "report.html").is_file()
    with pytest.raises(ValueError, match="no such file or folder"):
        pathwarp.batch([str(tmp_path / "none.yaml")])
    with pytest.raises(ValueError, match="summary.json"):
        pathwarp.report(str(tmp_path))
