"""Benchmark (not a test): Table.eval over a NumPy array of boom states
against a Python loop calling the library once per state, on the same
states, in the same process.  Prints states per second and the ratio.

    make bench-python            (PYTHONPATH=build/python python3 python/bench/bench_eval.py)

Goal: >= 1e6 states per second for the vectorised eval on this machine."""

import os
import statistics
import sys
import time

import numpy as np

import boomtab
from boomtab import ffi, lib

N = int(os.environ.get("BENCH_STATES", 1_000_000))
N_LOOP = min(N, 50_000)  # the loop runs on the first N_LOOP of the same states
REPEATS = 5


def states(n, n_booms, seed=1):
    """One boom shortened per state (a random boom, fraction and mode)."""
    rng = np.random.default_rng(seed)
    f = np.ones((n, n_booms))
    k = rng.integers(0, n_booms, n)
    f[np.arange(n), k] = rng.uniform(0, 1, n)
    m = np.zeros((n, n_booms), np.int32)
    m[np.arange(n), k] = rng.integers(0, 2, n)
    return f, m


def python_loop(t, f, m):
    """The fastest plain loop: one bt_state reused, one bt_eval call per state."""
    s = ffi.new("bt_state *")
    r = ffi.new("bt_eval_result *")
    lib.bt_state_init(s, f.shape[1])
    mpa = np.empty((len(f), 3))
    for i, (fi, mi) in enumerate(zip(f.tolist(), m.tolist())):
        for k in range(len(fi)):
            s.boom[k].fraction = fi[k]
            s.boom[k].mode = mi[k]
        if lib.bt_eval(t._t, s, r) != lib.BT_OK:
            raise boomtab.Error(lib.bt_eval(t._t, s, r), "loop", index=i)
        mpa[i] = (r.mpa[0], r.mpa[1], r.mpa[2])
    return mpa


def timed(fn):
    """Median wall-clock and CPU (all threads of the process) seconds."""
    wall, cpu = [], []
    for _ in range(REPEATS):
        t0, c0 = time.perf_counter(), time.process_time()
        res = fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return statistics.median(wall), statistics.median(cpu), res


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else \
        [p for p in boomtab.default_table_paths() if p.endswith("-f0.30.btab")][0]
    t = boomtab.Table.load(path)
    f, m = states(N, t.boom_count)
    cpus = os.cpu_count() or 1
    print(f"bench-python: {path}, {N} states (one boom shortened, random), medians of {REPEATS}; "
          f"Python loop on the first {N_LOOP}")
    print(f"  {'':40s} {'states/s':>12s} {'ratio':>6s} {'per CPU-s':>12s}")
    t_loop, c_loop, mpa_loop = timed(lambda: python_loop(t, f[:N_LOOP], m[:N_LOOP]))
    rate_loop = N_LOOP / t_loop
    print(f"  {'Python loop, one bt_eval per state':40s} {rate_loop:12.0f} {1:6d} "
          f"{N_LOOP / c_loop:12.0f}")
    out = np.zeros(N, boomtab.EVAL_DTYPE)
    rows = [("Table.eval, 1 thread, new result array", dict(threads=1)),
            (f"Table.eval, {cpus} threads, new result array", dict(threads=cpus)),
            ("Table.eval, 1 thread, out= reused", dict(threads=1, out=out)),
            (f"Table.eval, {cpus} threads, out= reused", dict(threads=cpus, out=out))]
    best = 0
    for label, kw in rows:
        dt, dc, res = timed(lambda: t.eval(f, m, **kw))
        if not np.array_equal(res["mpa"][:N_LOOP], mpa_loop):
            raise SystemExit("bench-python: the vectorised eval differs from the loop")
        rate = N / dt
        best = max(best, rate)
        print(f"  {label:40s} {rate:12.0f} {rate / rate_loop:6.0f} {N / dc:12.0f}")
    goal = 1e6
    print(f"  best {best:.3g} states/s (wall clock): goal >= {goal:.0e} "
          f"{'met' if best >= goal else 'NOT met'} (load average {os.getloadavg()[0]:.1f} on "
          f"{cpus} CPUs; per CPU-s: states per second of CPU time the process got)")


if __name__ == "__main__":
    main()
