#!/usr/bin/env python3
"""Sweep a parameter and tabulate the verdicts: the car's parallel park replayed at
several top speeds (simulation.max_speed), planned and replayed on a thread pool.

    PYTHONPATH=build/python python3 examples/sweep.py 0.5 1 2 4
"""
import argparse
import concurrent.futures
import copy
import os

import yaml

import pathwarp

HERE = os.path.dirname(os.path.abspath(__file__))


def run(base, speed):
    d = copy.deepcopy(base)
    d.setdefault("simulation", {})["max_speed"] = speed
    scenario = pathwarp.Scenario.from_dict(d, path=os.path.join(HERE, "sweep.yaml"))
    plan = pathwarp.plan(scenario)  # the GIL is released: the threads run in parallel
    report = pathwarp.replay(plan, open_loop=False)
    return speed, plan, report


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("speeds", nargs="*", type=float, default=[0.5, 1.0, 2.0, 4.0])
    parser.add_argument("--scenario", default=os.path.join(HERE, "..", "scenarios",
                                                           "car-parallel-park.yaml"))
    parser.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()
    with open(args.scenario) as f:
        base = yaml.safe_load(f)

    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        results = list(pool.map(lambda s: run(base, s), args.speeds))

    print(f"{'max_speed (m/s)':>15}  {'planner':<10} {'tracking (mm)':>13} {'slip (mm/s)':>11}  verdict")
    for speed, plan, r in results:
        slip = max(r.slip.max_lateral_mps, r.slip.max_longitudinal_mps)
        print(f"{speed:>15.2f}  {plan.status:<10} {1e3 * r.tracking.max_position_error_m:>13.2f} "
              f"{1e3 * slip:>11.2f}  {r.verdict}")


if __name__ == "__main__":
    main()
