"""One jkrdem benchmark run in its own process; prints one JSON line.

    python bench/run_jkrdem.py --data FILE | --tile NX NY   --model jkr|hertz --steps N
"""
from __future__ import annotations

import argparse
import json
import time

T_IMPORT = time.time()

from workloads import SHIPPED_10K, build  # noqa: E402


def peak_rss_mb() -> float:
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--data")
    p.add_argument("--tile", nargs=2, type=int)
    p.add_argument("--model", default="jkr")
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--threads", type=int)
    p.add_argument("--spawned", type=float, help="time.time() when the parent started us")
    a = p.parse_args()
    if a.tile:
        # the 1M bed is tiled in memory: parsing a 1M-line text file would dominate peak memory
        from jkrdem.io.lammps_data import read_sphere_data, tile
        data = tile(read_sphere_data(SHIPPED_10K), *a.tile)
    else:
        data = a.data
    sim = build(data, a.model, threads=a.threads)
    rss_before = peak_rss_mb()
    sim.run(0)
    first_step = time.time()
    t = time.perf_counter()
    sim.run(a.steps)
    timed = time.perf_counter() - t
    print(json.dumps({
        "code": "jkrdem", "n": sim.state.n, "steps": a.steps, "timed_s": timed,
        "pps": sim.state.n * a.steps / timed if a.steps else float("nan"),
        "startup_s": first_step - (a.spawned or T_IMPORT), "rss_peak_mb": peak_rss_mb(),
        "rss_after_load_mb": rss_before, "builds": sim.neighbor.builds,
    }))


if __name__ == "__main__":
    main()
