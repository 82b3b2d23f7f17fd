"""pathwarp: path-space motion planning for cars with trailers, MuJoCo replay, video.

    import pathwarp
    scenario = pathwarp.Scenario.load("scenarios/tt-dock-collision.yaml")
    plan = pathwarp.plan(scenario)            # numpy arrays: plan.t, plan.states, ...
    report = pathwarp.replay(plan)            # report.json's fields as attributes
    print(plan.status, report.verdict, report.tracking.max_position_error_m)
    v = pathwarp.validate(plan, samples=50, jobs=2)   # validation.json's fields
    print(v.success_probability, v.passed)

Bad input raises ValueError with the command line's one-line message
("FILE: KEY: problem"). plan(), replay(), render(), validate() and batch() release the GIL,
so threads run them in parallel. Units and fields: docs/interfaces.md.
"""

import json as _json
import os as _os
import sys as _sys
import tempfile as _tempfile

from . import _build


def _check_interpreter():
    """A clear ImportError when this interpreter cannot load the module; numpy from the
    build's interpreter (e.g. Debian's python3-numpy) when this one, of the same version
    (e.g. a pyenv python3), has none."""
    if _sys.version_info[:2] != _build.PYTHON_VERSION:
        raise ImportError(
            f"pathwarp was built for Python {'.'.join(map(str, _build.PYTHON_VERSION))} "
            f"({_build.PYTHON}); this is {_sys.version.split()[0]} ({_sys.executable}): run it "
            f"with {_build.PYTHON} or configure with -DPython3_EXECUTABLE={_sys.executable}")
    try:
        import numpy  # noqa: F401
    except ImportError:
        if _build.NUMPY_DIR and _os.path.isdir(_build.NUMPY_DIR):
            _sys.path.append(_build.NUMPY_DIR)  # last: this interpreter's packages win
        try:
            import numpy  # noqa: F401,F811
        except ImportError:
            raise ImportError(f"pathwarp needs numpy (Debian: python3-numpy, for "
                              f"{_build.PYTHON})") from None


_check_interpreter()

from . import _core  # noqa: E402

Scenario = _core.Scenario
Plan = _core.Plan


def _flag(function, name, value):
    """`value` as a bool when it is True or False (numpy's booleans too); TypeError naming
    the function and argument otherwise (an int or a string is no flag)."""
    import numpy
    if isinstance(value, (bool, numpy.bool_)):
        return bool(value)
    raise TypeError(f"{function}(): {name}: expected True or False, got {value!r}")

__all__ = ["Scenario", "Plan", "Report", "Validation", "plan", "replay", "render", "validate",
           "batch", "report"]


def _to_plain(value):
    """numpy scalars and arrays to JSON-compatible Python values."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"cannot use {type(value).__name__} in a scenario")


def _scenario_from_dict(data, path="<dict>"):
    """A Scenario from a dict with the keys of the scenario file (docs/scenario-format.md).

    The same keys, defaults and checks as Scenario.load; `path` names the scenario
    in messages and its folder resolves relative paths (meshes, initial_guess.from,
    from_plan). Raises ValueError("PATH: KEY: problem") on bad input.
    """
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a mapping (dict) at the top level, got "
                         f"{type(data).__name__}")
    try:
        text = _json.dumps(data, default=_to_plain, allow_nan=False, indent=1)
    except ValueError as e:  # NaN or infinity
        raise ValueError(f"{path}: expected finite numbers ({e})") from None
    except TypeError as e:
        raise ValueError(f"{path}: {e}") from None
    return _core.Scenario._from_text(text, path)


Scenario.from_dict = staticmethod(_scenario_from_dict)


class _Record:
    """A JSON object with its keys as attributes (nested objects too)."""

    __slots__ = ("_data",)

    def __init__(self, data):
        object.__setattr__(self, "_data", data)

    def __getattr__(self, name):
        try:
            return _wrap(self._data[name])
        except KeyError:
            raise AttributeError(name) from None

    def __getitem__(self, name):
        return _wrap(self._data[name])

    def __contains__(self, name):
        return name in self._data

    def __dir__(self):
        return list(self._data.keys())

    def keys(self):
        return self._data.keys()

    def to_dict(self):
        return _json.loads(_json.dumps(self._data))

    def __repr__(self):
        return f"{type(self).__name__}({self._data!r})"


def _wrap(value):
    if isinstance(value, dict):
        return _Record(value)
    if isinstance(value, list):
        return [_wrap(v) for v in value]
    return value


class Report(_Record):
    """The replay's report: the fields of report.json (INTERFACES.md section 5) as
    attributes, e.g. report.feasible, report.verdict, report.tracking.max_position_error_m,
    report.checks[0].name. SI units, angles in degrees. to_dict() gives the JSON object."""

    __slots__ = ()

    def save(self, path):
        """Writes report.json at `path` (atomically: a temporary file, then a rename)."""
        folder = _os.path.dirname(_os.path.abspath(path))
        _os.makedirs(folder, exist_ok=True)
        fd, tmp = _tempfile.mkstemp(dir=folder, prefix=".report.", suffix=".tmp")
        try:
            with _os.fdopen(fd, "w") as f:
                _json.dump(self._data, f, indent=2)
                f.write("\n")
            _os.replace(tmp, path)
        except BaseException:
            if _os.path.exists(tmp):
                _os.unlink(tmp)
            raise

    def __repr__(self):
        return f"<pathwarp.Report {self._data.get('verdict', '?')!r}>"


class Validation(_Record):
    """The result of validate(): the fields of validation.json (docs/scenario-format.md,
    "validation") as attributes, e.g. v.passed, v.success_probability,
    v.success_interval_95, v.failures, v.percentiles.max_position_error_m.p95,
    v.results[0].feasible. to_dict() gives the JSON object."""

    __slots__ = ()

    def __repr__(self):
        d = self._data
        return (f"<pathwarp.Validation {d.get('successes', '?')}/{d.get('evaluated', '?')} "
                f"feasible, passed={d.get('passed', '?')}>")


def plan(scenario, optimize=False):
    """Plans `scenario` (a Scenario). Returns a Plan: numpy arrays t (N), states (N x n),
    inputs (N x m), coefficients (m x (2K+1)); status, iterations, history, ...
    Non-convergence is not an error: see plan.status / plan.converged.
    optimize=True runs the optimization once feasible as `pathwarp plan --optimize` does: the
    scenario's planner.objective, or the default weights when it gives none (the scenario
    itself is not changed); plan.to_json() then holds "cost" and "optimization".
    plan.solve_interval is the (start, end) of the solve in seconds of time.monotonic(),
    the span during which the GIL was released."""
    if not isinstance(scenario, _core.Scenario):
        raise TypeError(f"plan(): expected a pathwarp.Scenario, got {type(scenario).__name__}")
    p, start, end = _core.plan(scenario, _flag("plan", "optimize", optimize))
    p._scenario = scenario  # replay() and render() use it
    p.solve_interval = (start, end)
    return p


def _plan_scenario(p, scenario):
    if scenario is not None:
        return scenario
    s = getattr(p, "_scenario", None)
    if s is not None:
        return s
    if not p.scenario_file:
        raise ValueError("<plan>: scenario_file: missing: the plan does not name its scenario "
                         "file (pass scenario=...)")
    return Scenario.load(p.scenario_file)


def _plan_path(p):
    return getattr(p, "_path", "") or ""


def replay(plan, scenario=None, controller=None, timestep=None, open_loop=True):
    """Replays `plan` in MuJoCo (as `pathwarp replay`). `scenario`: the world to replay in
    (default: the one it was planned for, or the plan's scenario_file); `controller`:
    "tracking" or "open-loop" (default: the scenario's); `timestep` in s (default: the
    scenario's); `open_loop`: also replay open loop for comparison. Returns a Report."""
    s = _plan_scenario(plan, scenario)
    text = _core.replay(plan, s, controller, timestep, bool(open_loop), _plan_path(plan))
    return Report(_json.loads(text))


def render(plan, video, camera="top", size=(640, 480), fps=30, snapshots=(), scenario=None,
           controller=None, timestep=None):
    """Replays `plan` and renders it into the MP4 file `video` (H.264), plus
    "<video>_final.png" and PNG stills at the `snapshots` times (s). `camera`: "top" or
    "chase"; `size`: (width, height). Returns the replay's Report."""
    s = _plan_scenario(plan, scenario)
    w, h = size
    text = _core.render(plan, s, str(video), camera, (int(w), int(h)), int(fps),
                        [float(t) for t in snapshots], controller, timestep, _plan_path(plan))
    return Report(_json.loads(text))


def validate(plan, samples=None, seed=None, jobs=1, output=None, shard=None, scenario=None,
             figures=True):
    """Monte Carlo validation of `plan` (a Plan or a plan.json path) under the scenario's
    validation.perturbations, as `pathwarp validate PLAN --samples N --seed S -j J -o DIR
    --shard I/N --scenario FILE [--no-figures]`: `samples` and `seed` default to the
    scenario's validation.samples and validation.seed; `jobs` threads (the results do not
    depend on them); `shard` "I/N" runs only that block of samples; `scenario` (a
    Scenario or a path) defaults to the one the plan was made for, or its scenario_file.
    With `output` (a folder), writes validation.json, validation_traces.csv and (with
    `figures`) the figures there; without it, writes nothing. Returns a Validation; a
    failed validation is not an error (see .passed). Bad input raises ValueError."""
    if isinstance(plan, (str, _os.PathLike)):
        plan = Plan.load(plan)
    if not isinstance(plan, _core.Plan):
        raise TypeError(f"validate(): expected a pathwarp.Plan or a path, got "
                        f"{type(plan).__name__}")
    if isinstance(scenario, (str, _os.PathLike)):
        scenario = Scenario.load(str(scenario))
    s = _plan_scenario(plan, scenario)
    for name, value in (("samples", samples), ("seed", seed), ("jobs", jobs)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, int)):
            raise ValueError(f"{name}: expected an integer, got {value!r}")
    if seed is not None and seed >= 2**63:
        raise ValueError(f"seed: expected an integer below 2^63, got {seed}")
    if samples is not None and not -2**31 <= samples < 2**31:
        raise ValueError(f"samples: expected an integer from 1 to 100000000, got {samples}")
    if not -2**31 <= jobs < 2**31:
        raise ValueError(f"jobs: expected an integer from 1 to 1024, got {jobs}")
    text = _core.validate(plan, s, _plan_path(plan), samples, seed, jobs,
                          "" if shard is None else str(shard),
                          "" if output is None else str(output), bool(figures))
    return Validation(_json.loads(text))


def batch(paths, jobs=0, output=None, baseline=None, report=True, optimize=False):
    """Plans and replays every scenario file in `paths` (files or folders of *.yaml) on
    `jobs` threads (0: all cores), as `pathwarp batch`. With `output`, writes
    summary.json, summary.csv and (report=True) a folder per scenario and report.html
    there. Returns summary.json's object as a dict: {"passed", "scenarios": [row, ...]},
    plus "regressions" (one line each) when a `baseline` file is given.
    optimize=True optimizes every plan as `pathwarp batch --optimize` does; each row whose
    plan ran the optimization has "cost": {"before", "after"}."""
    if isinstance(paths, (str, _os.PathLike)):
        paths = [paths]
    summary, regressions = _core.batch([str(p) for p in paths], int(jobs),
                                       "" if output is None else str(output),
                                       "" if baseline is None else str(baseline), bool(report),
                                       _flag("batch", "optimize", optimize))
    result = _json.loads(summary)
    if baseline is not None:
        result["regressions"] = regressions
    return result


def report(directory):
    """Writes DIRECTORY/report.html for a batch or validation folder (as `pathwarp report`);
    returns its path."""
    return _core.report(str(directory))


_plan_load = Plan.load


def _load_plan(path):
    p = _plan_load(str(path))
    p._path = str(path)
    return p


Plan.load = staticmethod(_load_plan)


def _plan_json_key(key, default):
    def get(p):
        return _json.loads(p.to_json()).get(key, default)
    get.__doc__ = f"plan.json's {key!r} (as a dict or list; {default!r} when absent)"
    return property(get)


Plan.search = _plan_json_key("search", None)  # what the global search did
Plan.seeds = _plan_json_key("seeds", [])      # the seeds tried, in rank order
