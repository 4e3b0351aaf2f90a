"""One jkrdem benchmark run in its own process; prints one JSON line.

    python bench/run_jkrdem.py --workload NAME [--neighbor default|bin|multi] --steps N --threads T
    python bench/run_jkrdem.py --data FILE | --tile NX NY   --model jkr|hertz --steps N

NAME: a key of workloads.WORKLOADS (jkr-bed-10k, hertz-bed-20k, intruder, psd, pour, small, ...)
or drum-move / drum-conveyor. ``--data``/``--tile`` run the jkr-bed set-up (floor, Δt of the
1 mm spheres) on any data file.
"""
from __future__ import annotations

import argparse
import json
import time

T_IMPORT = time.time()

from workloads import SHIPPED_10K, build, build_workload  # noqa: E402


def peak_rss_mb() -> float:
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--workload")
    p.add_argument("--neighbor", default="default", choices=("default", "bin", "multi"))
    p.add_argument("--data")
    p.add_argument("--tile", nargs=2, type=int)
    p.add_argument("--model", default="jkr")
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--threads", type=int)
    p.add_argument("--spawned", type=float, help="time.time() when the parent started us")
    p.add_argument("--processors", help="'Px Py Pz' of an MPI run (default: jkrdem's choice)")
    p.add_argument("--fix", action="append", default=[],
                   help="'ID group style args' added before the run (fix balance ...)")
    a = p.parse_args()
    if a.workload:
        sim = build_workload(a.workload, threads=a.threads, neighbor=a.neighbor)
    else:
        if a.tile:
            # the 1M bed is tiled in memory: parsing a 1M-line text file would dominate peak memory
            from jkrdem.io.lammps_data import read_sphere_data, tile
            data = tile(read_sphere_data(SHIPPED_10K), *a.tile)
        else:
            data = a.data
        sim = build(data, a.model, threads=a.threads)
    if a.processors:
        sim.command(f"processors {a.processors}")
    for words in a.fix:
        sim.command(f"fix {words}")
    rss_before = peak_rss_mb()
    sim.run(0)
    first_step = time.time()
    cpu0 = time.process_time()
    t = time.perf_counter()
    sim.run(a.steps)
    timed = time.perf_counter() - t
    cpu = time.process_time() - cpu0
    n = sim.state.n
    out = {
        "code": "jkrdem", "workload": a.workload, "n": n, "steps": a.steps, "timed_s": timed,
        "cpu_s": cpu, "pps": n * a.steps / timed if a.steps else float("nan"),
        "ns_per_particle_step": 1e9 * timed / (n * a.steps) if a.steps else float("nan"),
        "startup_s": first_step - (a.spawned or T_IMPORT), "rss_peak_mb": peak_rss_mb(),
        "rss_after_load_mb": rss_before, "builds": sim.neighbor.builds,
        "pairs_in_list": int(sim.neighbor.n_pairs) if hasattr(sim.neighbor, "n_pairs") else -1,
    }
    if a.workload and a.workload.startswith("drum-"):
        v = sim.state.v
        out["flow"] = {"ke": float(0.5 * (sim.state.mass * (v * v).sum(1)).sum()),
                       "mean_vx": float(v[:, 0].mean()), "mean_vz": float(v[:, 2].mean()),
                       "drum_force": [float(c) for c in sim.fixes["drum"].compute_vector(sim)]}
    if sim.writes_output:           # rank 0 of an MPI run
        print(json.dumps(out))


if __name__ == "__main__":
    main()
