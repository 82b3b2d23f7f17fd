"""plan(), replay(), render() and validate() release the GIL, shown by wall time against CPU
time and by overlapping solves.

Three measurements:
  - Another thread's CPU time during the calls, against the calling thread's (independent
    of the machine's load): while one thread is inside plan(), a second thread spins in
    pure Python and reads its own CPU clock. If the call held the GIL, the spinning
    thread could not run at all during the call (up to a few switch intervals at its
    edges), however many cores are free; if the call releases it, the OS shares the
    cores between the two threads, so the spinner gets about as much CPU time as the
    caller, even on one busy core. The same measurement on a C call that holds the GIL
    (sorting a list) shows that the detector sees a held GIL.
  - A thread pool, by overlap (independent of the machine's load): two threads run plans,
    and the solves overlap in time. Each plan carries solve_interval, the (start, end) the
    C++ side reads from the monotonic clock after releasing the GIL and before taking it
    back. Were the GIL held there, the intervals of two threads could never overlap; as
    it is released, the OS runs both solves at once (on two cores, or time-sliced on one),
    so the intervals of the two threads overlap by most of their length.
  - A thread pool, by CPU time (the issue's case): two threads run plans, and the process's
    CPU time exceeds the wall time. This needs a second core free for a moment; a known
    GIL-free workload (hashlib) measured alongside tells whether the machine had one.
"""
import bisect
import concurrent.futures
import hashlib
import os
import random
import sys
import threading
import time

import pytest

import pathwarp
from conftest import CAR, DOCK

# a short switch interval keeps the GIL-held edges of a call (where the spinning thread
# may legitimately run) far below the call's length
SWITCH_INTERVAL_S = 0.0005


@pytest.fixture(autouse=True)
def short_switch_interval():
    old = sys.getswitchinterval()
    sys.setswitchinterval(SWITCH_INTERVAL_S)
    yield
    sys.setswitchinterval(old)


def spinner_cpu_share(call, repeats):
    """Runs `call` `repeats` times on a worker thread while this thread spins in Python.
    Returns this thread's CPU time inside the middle 80 % of the calls, relative to the
    worker's CPU time in them (scaled to 80 %): about 1 when the call releases the GIL
    (the OS shares the cores fairly, however loaded), about 0 when it holds it. Also
    returns the calls' mean wall time."""
    calls = []  # (wall start, wall end, worker CPU time in the call)
    done = threading.Event()

    def worker():
        try:
            for _ in range(repeats):
                start, cpu = time.perf_counter(), time.thread_time()
                call()
                calls.append((start, time.perf_counter(), time.thread_time() - cpu))
        finally:
            done.set()

    samples = []  # (wall, this thread's CPU time)
    thread = threading.Thread(target=worker)
    thread.start()
    while not done.is_set():
        samples.append((time.perf_counter(), time.thread_time()))
        for _ in range(500):  # spin some 10 us between samples
            pass
    thread.join()

    walls = [w for w, _ in samples]
    spinner = worker_cpu = 0.0
    for start, end, cpu in calls:
        lo, hi = start + 0.1 * (end - start), end - 0.1 * (end - start)
        worker_cpu += 0.8 * cpu
        first, last = bisect.bisect_left(walls, lo), bisect.bisect_right(walls, hi) - 1
        if last > first:
            spinner += samples[last][1] - samples[first][1]
    mean = sum(end - start for start, end, _ in calls) / len(calls)
    return spinner / worker_cpu, mean


def test_python_runs_while_a_plan_runs():
    scenario = pathwarp.Scenario.load(DOCK)
    share, mean = spinner_cpu_share(lambda: pathwarp.plan(scenario), 10)
    # held: 0 up to the edges (a few switch intervals per call); released: near 1, the
    # OS giving the two threads equal shares of the cores, whatever the machine's load
    assert share > 0.3, (f"during plan() calls ({1e3 * mean:.0f} ms each) another thread got "
                         f"{share:.2f} times the calling thread's CPU time")


def test_python_runs_while_a_replay_runs():
    plan = pathwarp.plan(pathwarp.Scenario.load(CAR))
    share, mean = spinner_cpu_share(lambda: pathwarp.replay(plan, open_loop=False), 3)
    assert share > 0.3, (f"during replay() calls ({1e3 * mean:.0f} ms each) another thread got "
                         f"{share:.2f} times the calling thread's CPU time")


def test_python_runs_while_a_render_runs(tmp_path):
    plan = pathwarp.plan(pathwarp.Scenario.load(CAR))
    video = str(tmp_path / "car.mp4")
    share, mean = spinner_cpu_share(
        lambda: pathwarp.render(plan, video=video, size=(160, 120), fps=10), 1)
    assert share > 0.3, (f"during render() calls ({1e3 * mean:.0f} ms each) another thread got "
                         f"{share:.2f} times the calling thread's CPU time")


def test_python_runs_while_a_validation_runs():
    plan = pathwarp.plan(pathwarp.Scenario.load(CAR))
    share, mean = spinner_cpu_share(lambda: pathwarp.validate(plan, samples=2), 1)
    assert share > 0.3, (f"during validate() calls ({1e3 * mean:.0f} ms each) another thread "
                         f"got {share:.2f} times the calling thread's CPU time")


def test_the_detector_sees_a_held_gil():
    # sorting a list in C holds the GIL throughout: the spinner gets (almost) nothing
    data = [random.random() for _ in range(400_000)]
    share, mean = spinner_cpu_share(lambda: sorted(data), 10)
    assert mean > 0.02, f"the sort takes {1e3 * mean:.1f} ms, too short to tell"
    assert share < 0.1, f"the spinner got {share:.2f} times the CPU time of a GIL-holding call"


def overlap_s(a, b):
    """Total time (s) during which an interval of `a` and one of `b` both run."""
    return sum(max(0.0, min(e1, e2) - max(s1, s2)) for s1, e1 in a for s2, e2 in b)


def test_a_thread_pool_overlaps_the_solves():
    scenario = pathwarp.Scenario.load(DOCK)  # some 50 ms a plan
    start = threading.Barrier(2)

    def worker():
        start.wait()
        return [pathwarp.plan(scenario).solve_interval for _ in range(6)]

    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        a, b = pool.map(lambda _: worker(), range(2))
    for s, e in a + b:
        assert s < e
    # intervals of one thread follow each other
    assert all(e1 <= s2 for (_, e1), (s2, _) in zip(a, a[1:]))
    both = overlap_s(a, b)
    shorter = min(sum(e - s for s, e in a), sum(e - s for s, e in b))
    # held GIL: 0 exactly; released: the threads' solves share the wall clock. The bound
    # leaves room for the ends, where one thread's solves may run alone
    assert both > 0.25 * shorter, (f"the two threads' solves overlapped {1e3 * both:.0f} ms of "
                                   f"{1e3 * shorter:.0f} ms")


def cpu_over_wall(job, count, workers=2):
    wall0, cpu0 = time.perf_counter(), time.process_time()
    with concurrent.futures.ThreadPoolExecutor(workers) as pool:
        results = list(pool.map(lambda _: job(), range(count)))
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    return cpu / wall, results


def hash_job(data=os.urandom(1 << 24)):
    # hashlib releases the GIL for large buffers: the control for a free second core
    hashlib.sha256(data).digest()


def test_a_thread_pool_runs_plans_in_parallel():
    assert (os.cpu_count() or 1) >= 2, "this test needs two cores"
    scenario = pathwarp.Scenario.load(DOCK)  # some 50 ms a plan
    best = control = 0.0
    for _ in range(8):
        ratio, plans = cpu_over_wall(lambda: pathwarp.plan(scenario), 16)
        assert all(p.converged for p in plans)
        best = max(best, ratio)
        if best > 1.3:
            break
        control = max(control, cpu_over_wall(hash_job, 8)[0])
    if best <= 1.3 and control <= 1.3:
        # no second core was free for a moment in any attempt: the machine cannot show
        # it now (the tests above still show the GIL released)
        pytest.skip(f"machine busy: 2 threads of GIL-free hashing reached CPU/wall "
                    f"{control:.2f} only; plans {best:.2f}")
    assert best > 1.3, (f"2 threads planning: CPU time / wall time = {best:.2f}, while "
                        f"GIL-free hashing reached {control:.2f}")


def test_the_pool_measurement_sees_a_held_gil():
    # pure Python holds the GIL: the same measurement stays near 1
    ratio, _ = cpu_over_wall(lambda: sum(i * i for i in range(1_000_000)), 4)
    assert ratio < 1.15, f"CPU time / wall time = {ratio:.2f} for GIL-bound work"
