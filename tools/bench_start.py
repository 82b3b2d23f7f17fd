#!/usr/bin/env python3
"""Process overhead of the pathwarp command line (docs/performance.md, "Start").

Runs each command REPEAT times (after one warm-up run) and reports the median
wall time, CPU time (user + system) and peak resident memory (getrusage of the
child) of:
  pathwarp --help, pathwarp-full --help, and pathwarp plan SCENARIO
(the light front end) against pathwarp-full plan SCENARIO; for plan, the
overhead is the wall time minus the solve time the plan reports
(plan.json solve_time_ms). Usage: tools/bench_start.py [BUILD_DIR] [SCENARIO] [REPEAT]
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
build = sys.argv[1] if len(sys.argv) > 1 else os.path.join(top, "build")
scenario = sys.argv[2] if len(sys.argv) > 2 else os.path.join(top, "scenarios", "car-parallel-park.yaml")
repeat = int(sys.argv[3]) if len(sys.argv) > 3 else 30
bin_dir = os.path.join(build, "bin")


def run(args):
    """wall seconds, CPU seconds (user + system) and peak RSS (MiB) of one run"""
    start = time.perf_counter()
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    code = os.waitstatus_to_exitcode(status)
    if code not in (0, 2):
        sys.exit(f"{' '.join(args)}: exit code {code}")
    return wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0


def measure(name, args, out_dir=None):
    run(args)  # warm-up (page cache)
    walls, cpus, rss, solves = [], [], [], []
    for _ in range(repeat):
        w, c, r = run(args)
        walls.append(w * 1e3)
        cpus.append(c * 1e3)
        rss.append(r)
        if out_dir:
            with open(os.path.join(out_dir, "plan.json")) as f:
                solves.append(json.load(f)["solve_time_ms"])
    row = {"command": name, "wall_ms": statistics.median(walls), "cpu_ms": statistics.median(cpus),
           "rss_mib": statistics.median(rss)}
    if solves:
        row["solve_ms"] = statistics.median(solves)
        row["overhead_ms"] = statistics.median(w - s for w, s in zip(walls, solves))
    return row


rows = []
with tempfile.TemporaryDirectory() as tmp:
    for exe in ("pathwarp", "pathwarp-full"):
        rows.append(measure(f"{exe} --help", [os.path.join(bin_dir, exe), "--help"]))
    for exe in ("pathwarp", "pathwarp-full"):
        out = os.path.join(tmp, exe)
        rows.append(measure(f"{exe} plan {os.path.basename(scenario)}",
                            [os.path.join(bin_dir, exe), "plan", scenario, "-o", out], out))

print(f"median of {repeat} runs ({os.uname().nodename}, load {os.getloadavg()[0]:.1f})")
print("| command | wall (ms) | CPU (ms) | solve (ms) | wall - solve (ms) | peak RSS (MiB) |")
print("| --- | --- | --- | --- | --- | --- |")
for r in rows:
    solve = f"{r['solve_ms']:.1f}" if "solve_ms" in r else ""
    over = f"{r['overhead_ms']:.1f}" if "overhead_ms" in r else ""
    print(f"| `{r['command']}` | {r['wall_ms']:.1f} | {r['cpu_ms']:.1f} | {solve} | {over} | "
          f"{r['rss_mib']:.1f} |")
