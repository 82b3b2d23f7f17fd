#!/usr/bin/env python3
"""Validate a plan under model error and print the success rate and the checks that fail:
the Monte Carlo run of `pathwarp validate`, from Python.

    PYTHONPATH=build/python python3 examples/validate.py scenarios/tt-dock-collision.yaml \
        --samples 50 -j 2
"""
import argparse
import os

import pathwarp


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario")
    parser.add_argument("--samples", type=int, default=20)
    parser.add_argument("--seed", type=int, default=None)
    parser.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("-o", "--output", default=None,
                        help="folder for validation.json and the figures")
    args = parser.parse_args()

    plan = pathwarp.plan(pathwarp.Scenario.load(args.scenario))
    print(f"{plan.scenario}: {plan.status} after {plan.iterations} iterations")
    v = pathwarp.validate(plan, samples=args.samples, seed=args.seed, jobs=args.jobs,
                          output=args.output)
    lo, hi = v.success_interval_95
    print(f"{v.successes}/{v.evaluated} samples feasible: success {v.success_probability:.3f} "
          f"(95 % interval {lo:.3f} .. {hi:.3f}), required {v.min_success}: "
          f"{'passed' if v.passed else 'FAILED'}")
    for check, count in v.failures.to_dict().items():
        if count:
            print(f"  {check} failed in {count}")
    p = v.percentiles.max_position_error_m
    print(f"  tracking error (m): p50 {p.p50:.4f}, p95 {p.p95:.4f}, max {p.max:.4f}")


if __name__ == "__main__":
    main()
