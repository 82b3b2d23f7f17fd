#!/usr/bin/env python3
"""Plan a scenario and plot the path and the angles with matplotlib.

    PYTHONPATH=build/python python3 examples/plan_and_plot.py scenarios/tt-dock-collision.yaml -o out/plot.png
"""
import argparse
import os

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pathwarp  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default="scenarios/tt-dock-collision.yaml")
    parser.add_argument("-o", "--output", default="out/plan_and_plot.png")
    args = parser.parse_args()

    scenario = pathwarp.Scenario.load(args.scenario)
    plan = pathwarp.plan(scenario)
    print(f"{scenario.name}: {plan.status} after {plan.iterations} iterations, "
          f"{plan.solve_time_ms:.1f} ms, end-point error {plan.end_point_error:.2g}")

    names = plan.state_names
    x, y = plan.states[:, names.index("x")], plan.states[:, names.index("y")]
    fig, (top, angles) = plt.subplots(1, 2, figsize=(11, 4.5))
    top.plot(x, y, label="tractor rear axle")
    top.plot(x[0], y[0], "go", label="start")
    top.plot(scenario.goal[0], scenario.goal[1], "rx", label="goal")
    top.set_aspect("equal")
    top.set_xlabel(f"x ({plan.units})")
    top.set_ylabel(f"y ({plan.units})")
    top.legend()
    top.set_title(f"{scenario.name}: {plan.status}")

    angles.plot(plan.t, np.degrees(plan.states[:, names.index("steering")]), label="steering")
    heading = plan.states[:, names.index("heading")]
    for k in range(1, scenario.num_trailers + 1):
        trailer = plan.states[:, names.index(f"trailer{k}_heading")]
        jackknife = np.degrees(np.angle(np.exp(1j * (heading - trailer))))
        angles.plot(plan.t, jackknife, label=f"jackknife {k}")
        heading = trailer
    angles.set_xlabel("normalized time")
    angles.set_ylabel("deg")
    angles.legend()
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    fig.savefig(args.output, dpi=100)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
