"""jkrdem against LAMMPS, side by side: the one benchmark command.

    python bench/run.py                      # start-up + beds: jkr/hertz × 10k/100k × 1/2 threads, 3 pairs
    python bench/run.py --suite all          # + pour, scaling to 1M with memory, start-up times
    python bench/run.py --suite beds --sizes 10k --pairs 5 --load 1   # with one core kept busy
    python bench/run.py --suite mesh --threads 1   # 100k bed: 10k-triangle mesh box vs 5 planes

Runs alternate A (jkrdem) B (LAMMPS) A B ... on the same data file, each in a fresh process;
LAMMPS uses 1 and 2 MPI ranks (pair granular has no OpenMP variant) where jkrdem uses 1 and 2
threads. Prints particle-steps/s, the ratio of every pair and its median, peak RSS, and writes
everything to bench/results/. Needs the bench extra: pip install '.[bench]'.
"""
from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import lammps_env  # noqa: E402
import make_data  # noqa: E402
from workloads import DATA_DIR  # noqa: E402
from machine_info import machine  # noqa: E402

SIZES = {"10k": "jkr-bed-10k.data", "100k": "jkr-bed-100k.data"}
LOOP = re.compile(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
_RSS_WRAPPER = ("import resource, subprocess, sys, json; r = subprocess.run(sys.argv[1:], "
                "capture_output=True, text=True); print(r.stdout); print(r.stderr, file=sys.stderr); "
                "print('RSS_KB', resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); "
                "sys.exit(r.returncode)")


def run_jkrdem(data: str | None, model: str, steps: int, threads: int, env_extra=None,
               tile=None) -> dict:
    cmd = [sys.executable, str(HERE / "run_jkrdem.py"), "--model", model, "--steps", str(steps),
           "--threads", str(threads), "--spawned", repr(time.time())]
    cmd += ["--tile", *map(str, tile)] if tile else ["--data", data]
    env = dict(os.environ, NUMBA_NUM_THREADS=str(threads), **(env_extra or {}))
    out = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if out.returncode != 0:
        raise RuntimeError(f"jkrdem run failed:\n{out.stderr}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def run_lammps(data: str, model: str, steps: int, ranks: int) -> dict:
    cmd = lammps_env.lmp_command(ranks) + [
        "-in", str(HERE / "lammps_inputs" / "bench.in"), "-var", "DATA", data, "-var", "MODEL",
        model, "-var", "NSTEP", str(steps), "-log", "none", "-nocite", "-echo", "none"]
    out = subprocess.run([sys.executable, "-c", _RSS_WRAPPER, *cmd], capture_output=True,
                         text=True, env=lammps_env.lmp_env())
    loop = LOOP.search(out.stdout)
    if out.returncode != 0 or loop is None:
        raise RuntimeError(f"LAMMPS run failed:\n{out.stdout[-2000:]}\n{out.stderr[-2000:]}")
    seconds, procs, nsteps, natoms = float(loop[1]), int(loop[2]), int(loop[3]), int(loop[4])
    rss = int(out.stdout.split("RSS_KB")[-1].split()[0]) if "RSS_KB" in out.stdout else \
        int(out.stderr.split("RSS_KB")[-1].split()[0]) if "RSS_KB" in out.stderr else -1
    return {"code": "lammps", "n": natoms, "steps": nsteps, "timed_s": seconds,
            "pps": natoms * nsteps / seconds, "ranks": procs, "rss_peak_mb": rss / 1024.0}


class Burner:
    """Keeps ``cores`` cores busy (the contended case: a user's machine is never idle)."""

    def __init__(self, cores: int):
        self.procs = [subprocess.Popen([sys.executable, "-c", "while True: pass"])
                      for _ in range(cores)]

    def stop(self):
        for p in self.procs:
            p.kill()


def warm_up(model: str, data: str) -> None:
    """Compile and cache every kernel before timing: the first process after a code change
    would otherwise compile the step-loop kernels inside its timed phase."""
    run_jkrdem(data, model, 3, 1)


def beds(args, results):
    for model in args.models:
        for size in args.sizes:
            data = str(DATA_DIR / SIZES[size])
            warm_up(model, data)
            for threads in args.threads:
                rows = []
                for k in range(args.pairs):
                    a = run_jkrdem(data, model, args.steps, threads)
                    b = run_lammps(data, model, args.steps, threads)
                    rows.append({"jkrdem": a, "lammps": b, "ratio": a["pps"] / b["pps"]})
                    print(f"  {model}-bed {size} {threads} thr/rank pair {k + 1}: jkrdem "
                          f"{a['pps']:.3g}  LAMMPS {b['pps']:.3g}  ratio {rows[-1]['ratio']:.2f}",
                          flush=True)
                ratios = [r["ratio"] for r in rows]
                summary = {"workload": f"{model}-bed", "size": size, "threads": threads,
                           "pairs": rows, "ratio_min": min(ratios),
                           "ratio_median": statistics.median(ratios), "ratio_max": max(ratios),
                           "jkrdem_pps_median": statistics.median(r["jkrdem"]["pps"] for r in rows),
                           "lammps_pps_median": statistics.median(r["lammps"]["pps"] for r in rows),
                           "jkrdem_rss_mb": max(r["jkrdem"]["rss_peak_mb"] for r in rows),
                           "lammps_rss_mb": max(r["lammps"]["rss_peak_mb"] for r in rows)}
                results["beds"].append(summary)
                print(f"{model}-bed {size} {threads}: median ratio {summary['ratio_median']:.2f} "
                      f"(min {summary['ratio_min']:.2f}, max {summary['ratio_max']:.2f}); peak RSS "
                      f"jkrdem {summary['jkrdem_rss_mb']:.0f} MB, LAMMPS {summary['lammps_rss_mb']:.0f}"
                      " MB per rank", flush=True)


def pour(args, results):
    data = str(DATA_DIR / "pour-20k.data")
    warm_up("jkr", data)
    for threads in args.threads:
        rows = []
        for _ in range(args.pairs):
            a = run_jkrdem(data, "jkr", args.pour_steps, threads)
            b = run_lammps(data, "jkr", args.pour_steps, threads)
            rows.append({"jkrdem": a, "lammps": b, "ratio": a["pps"] / b["pps"]})
        ratios = [r["ratio"] for r in rows]
        results["pour"].append({"threads": threads, "pairs": rows,
                                "ratio_median": statistics.median(ratios),
                                "ratio_min": min(ratios), "ratio_max": max(ratios)})
        print(f"pour-20k {threads}: ratios {[f'{r:.2f}' for r in ratios]}, builds "
              f"{rows[0]['jkrdem']['builds']}", flush=True)


def scaling(args, results):
    """jkrdem alone, 1 thread: cost per particle-step and peak memory from 10k to 1M."""
    runs = [("10k", None, str(DATA_DIR / SIZES["10k"])), ("100k", None, str(DATA_DIR / SIZES["100k"])),
            ("1M", (10, 10), None)]
    warm_up("jkr", runs[0][2])
    for label, tile, data in runs:
        r = run_jkrdem(data, "jkr", args.scaling_steps, 1, tile=tile)
        r["size"] = label
        results["scaling"].append(r)
        print(f"scaling {label}: {r['pps']:.3g} p-steps/s, {1e9 / r['pps']:.0f} ns per "
              f"particle-step, peak RSS {r['rss_peak_mb']:.0f} MB", flush=True)
    small, big = results["scaling"][0], results["scaling"][-1]
    per_particle = (big["rss_peak_mb"] - small["rss_peak_mb"]) * 1024 * 1024 / (big["n"] - small["n"])
    results["memory_bytes_per_particle"] = per_particle
    print(f"memory above the 10k baseline: {per_particle:.0f} bytes per particle", flush=True)


def startup(args, results):
    data = str(DATA_DIR / SIZES["10k"])
    with tempfile.TemporaryDirectory() as tmp:
        env = {"NUMBA_CACHE_DIR": f"{tmp}/numba", "JKRDEM_CACHE_DIR": f"{tmp}/kernels"}
        cold = run_jkrdem(data, "jkr", 0, 1, env_extra=env)["startup_s"]
        warm = run_jkrdem(data, "jkr", 0, 1, env_extra=env)["startup_s"]
    results["startup"] = {"cold_s": cold, "warm_s": warm}
    print(f"start-up to the first step, 10k particles: cold {cold:.1f} s, warm {warm:.2f} s",
          flush=True)


def mesh(args, results):
    """jkrdem alone: the 100k bed in a ~10k-triangle box mesh against the same bed in 5 primitive
    planes, both in one process (bench/mesh_walls.py), per thread count."""
    for threads in args.threads:
        name = "mesh.json" if threads == 1 else f"mesh-{threads}threads.json"
        out = HERE / "results" / name
        cmd = [sys.executable, str(HERE / "mesh_walls.py"), "--threads", str(threads),
               "--repeats", str(args.pairs), "--out", str(out)]
        proc = subprocess.run(cmd, capture_output=True, text=True,
                              env=dict(os.environ, NUMBA_NUM_THREADS=str(threads)))
        if proc.returncode != 0:
            raise RuntimeError(f"mesh_walls.py failed:\n{proc.stderr}")
        r = json.loads(out.read_text())
        results["mesh"].append({"threads": threads, "file": str(out),
                                "planes_ns": r["planes"]["ns_per_particle_step_median"],
                                "mesh_ns": r["mesh"]["ns_per_particle_step_median"],
                                "ratio_median": r["ratio_median"],
                                "cpu_ratio_median": r["cpu_ratio_median"]})
        print(proc.stdout.strip().splitlines()[-2], flush=True)


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--suite", default="standard", help="standard = startup + beds",
                   choices=("standard", "beds", "pour", "scaling", "startup", "mesh", "all"))
    p.add_argument("--models", nargs="+", default=["jkr", "hertz"])
    p.add_argument("--sizes", nargs="+", default=["10k", "100k"], choices=list(SIZES))
    p.add_argument("--threads", nargs="+", type=int, default=[1, 2])
    p.add_argument("--pairs", type=int, default=3)
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--pour-steps", type=int, default=20000)
    p.add_argument("--scaling-steps", type=int, default=200)
    p.add_argument("--load", type=int, default=0, help="cores to keep busy while measuring")
    p.add_argument("--out", type=Path)
    args = p.parse_args(argv)
    try:
        lammps_env.lmp_command(max(args.threads))
    except FileNotFoundError as exc:
        if args.suite not in ("scaling", "startup", "mesh"):
            sys.exit(f"bench/run.py: {exc}")
    make_data.main()
    results = {"machine": machine(), "args": {k: str(v) for k, v in vars(args).items()},
               "beds": [], "pour": [], "scaling": [], "mesh": []}
    burner = Burner(args.load) if args.load else None
    try:
        suites = {"all": ("startup", "beds", "pour", "scaling", "mesh"),
                  "standard": ("startup", "beds")}.get(args.suite, (args.suite,))
        for name in suites:
            globals()[name](args, results)
    finally:
        if burner:
            burner.stop()
    out = args.out or HERE / "results" / f"{time.strftime('%Y%m%d-%H%M%S')}-{args.suite}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(results, indent=1))
    print(f"results written to {out}")
    return results


if __name__ == "__main__":
    main()
