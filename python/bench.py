"""Benchmark of the Python package (issue 12).

1. The Python overhead on the prototype's pulse simulation (6 A, 50 ms, then 1 s of cooling against a
   cold antagonist, 1 ms output: 1051 rows × 17 columns): `scenario.simulate()` (the whole trace as
   NumPy arrays and the summary as a dict) and `scenario.summary()` (the summary alone) against the
   Rust call `smasim_core::sim::simulate` timed in Rust on the same scenario.
2. The Monte Carlo's throughput on the machine's cores: serial, threads (the GIL is released in every
   run) and processes (`concurrent.futures`), runs per second.

    python python/bench.py [--runs N]
"""

import argparse
import os
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import smasim

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "examples", "python"))
from monte_carlo import draw, run_one  # noqa: E402


def per_call(f, repeat, number):
    """Median seconds per call over `repeat` batches of `number` calls."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(number):
            f()
        times.append((time.perf_counter() - t) / number)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=2000, help="Monte Carlo runs per mode (default 2000)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    args = ap.parse_args()

    sc = smasim.example("prototype")
    sc.simulate()  # warm up
    native = sc._native
    rust = statistics.median(native.time_simulate(50) / 50 for _ in range(7))
    full = per_call(sc.simulate, 7, 50)
    summ = per_call(sc.summary, 7, 50)
    build = per_call(lambda: smasim.example("prototype"), 7, 50)
    print(f"prototype pulse ({len(sc.simulate())} rows), median per call:")
    print(f"  Rust smasim_core::sim::simulate     {rust * 1e3:8.3f} ms")
    print(f"  Python scenario.simulate()          {full * 1e3:8.3f} ms  (+{(full - rust) * 1e6:.0f} µs, {100 * (full / rust - 1):.1f} %)")
    print(f"  Python scenario.summary()           {summ * 1e3:8.3f} ms  (+{(summ - rust) * 1e6:.0f} µs, {100 * (summ / rust - 1):.1f} %)")
    print(f"  smasim.example('prototype') (build) {build * 1e3:8.3f} ms")

    n, w = args.runs, args.workers
    jobs = draw(n, seed=1)
    results = {}
    t = time.perf_counter()
    serial = [run_one(j) for j in jobs]
    results["serial"] = time.perf_counter() - t
    with ThreadPoolExecutor(w) as ex:
        t = time.perf_counter()
        threaded = list(ex.map(run_one, jobs, chunksize=1))
        results[f"threads ({w})"] = time.perf_counter() - t
    with ProcessPoolExecutor(w) as ex:
        list(ex.map(run_one, jobs[:w]))  # start the workers
        t = time.perf_counter()
        procs = list(ex.map(run_one, jobs, chunksize=64))
        results[f"processes ({w})"] = time.perf_counter() - t
    assert serial == threaded == procs
    print(f"Monte Carlo of the prototype's tolerances, {n} runs (summary only), {os.cpu_count()} cores:")
    for k, v in results.items():
        print(f"  {k:<16} {v:7.2f} s  {n / v:8.0f} runs/s  ({v / n * 1e3:.2f} ms/run)")


if __name__ == "__main__":
    main()
