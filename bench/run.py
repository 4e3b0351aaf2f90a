"""jkrdem against LAMMPS, side by side: the one benchmark command.

    python bench/run.py                      # start-up + beds: jkr/hertz × 10k/100k × 1/2 threads, 3 pairs
    python bench/run.py --suite all          # + pour, scaling to 1M with memory, start-up times
    python bench/run.py --suite beds --sizes 10k --pairs 5 --load 1   # with one core kept busy
    python bench/run.py --suite mesh --threads 1   # 100k bed: 10k-triangle mesh box vs 5 planes
    python bench/run.py --suite issue10            # intruder, psd, pour, small, drum (each below)
    python bench/run.py --suite psd --pairs 1 --threads 1 --steps 200   # a quick look
    python bench/run.py --suite mpi --models jkr --sizes 10k  # 2 MPI ranks vs 1 and vs LAMMPS

Suites intruder and psd run jkrdem against LAMMPS with ``neighbor multi`` (size collections,
the comparison that counts) and with ``neighbor bin``, and jkrdem on the monodisperse bed of the
same N (hertz-bed-20k, jkr-bed-20k) in the same round, for the throughput ratio; small and pour
against LAMMPS; drum is jkrdem alone, the drum turning (move/mesh) against the drum at rest with
the same wall velocity (conveyor).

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
from workloads import DATA_DIR, WORKLOADS, Workload  # noqa: E402
from machine_info import machine  # noqa: E402

SIZES = {"10k": "jkr-bed-10k.data", "20k": "jkr-bed-20k.data", "100k": "jkr-bed-100k.data"}
LOOP = re.compile(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
_RSS_WRAPPER = ("import resource, subprocess, sys, json; r = subprocess.run(sys.argv[1:], "
                "capture_output=True, text=True); print(r.stdout); print(r.stderr, file=sys.stderr); "
                "print('RSS_KB', resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); "
                "sys.exit(r.returncode)")


def run_jkrdem(data: str | None, model: str, steps: int, threads: int, env_extra=None,
               tile=None, workload: str | None = None, neighbor: str = "default") -> dict:
    cmd = [sys.executable, str(HERE / "run_jkrdem.py"), "--model", model, "--steps", str(steps),
           "--threads", str(threads), "--spawned", repr(time.time())]
    if workload:
        cmd += ["--workload", workload, "--neighbor", neighbor]
    else:
        cmd += ["--tile", *map(str, tile)] if tile else ["--data", data]
    env = dict(os.environ, NUMBA_NUM_THREADS=str(threads), **(env_extra or {}))
    # this sandbox sets PYTHONDONTWRITEBYTECODE, which no installed package runs under: with it
    # every start-up would compile jkrdem's modules from source again (~0.13 s)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    out = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if out.returncode != 0:
        raise RuntimeError(f"jkrdem run failed:\n{out.stderr}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def run_lammps(data: str, model: str, steps: int, ranks: int, *, input_file: str = "bench.in",
               extra_vars: dict | None = None) -> dict:
    variables = {"DATA": data, "MODEL": model, "NSTEP": str(steps), **(extra_vars or {})}
    cmd = lammps_env.lmp_command(ranks) + ["-in", str(HERE / "lammps_inputs" / input_file)]
    for name, value in variables.items():
        cmd += ["-var", name, str(value)]
    cmd += ["-log", "none", "-nocite", "-echo", "none"]
    out = subprocess.run([sys.executable, "-c", _RSS_WRAPPER, *cmd], capture_output=True,
                         text=True, env=lammps_env.lmp_env())
    loop = LOOP.search(out.stdout)
    if out.returncode != 0 or loop is None:
        raise RuntimeError(f"LAMMPS run failed:\n{out.stdout[-2000:]}\n{out.stderr[-2000:]}")
    seconds, procs, nsteps, natoms = float(loop[1]), int(loop[2]), int(loop[3]), int(loop[4])
    rss = int(out.stdout.split("RSS_KB")[-1].split()[0]) if "RSS_KB" in out.stdout else \
        int(out.stderr.split("RSS_KB")[-1].split()[0]) if "RSS_KB" in out.stderr else -1
    neigh = re.search(r"Neighbor list builds = (\d+)", out.stdout)
    pair = re.search(r"^Pair\s*\|[^|]*\|[^|]*\|[^|]*\|[^|]*\|\s*([\d.]+)", out.stdout, re.M)
    neighs = re.search(r"Total # of neighbors = (\d+)", out.stdout)
    return {"code": "lammps", "n": natoms, "steps": nsteps, "timed_s": seconds,
            "pps": natoms * nsteps / seconds, "ranks": procs, "rss_peak_mb": rss / 1024.0,
            "ns_per_particle_step": 1e9 * seconds / (natoms * nsteps),
            "builds": int(neigh[1]) if neigh else -1,
            "pair_percent": float(pair[1]) if pair else -1.0,
            "neighbors": int(neighs[1]) if neighs else -1,
            "neighbor": variables.get("NEIGH", "bin")}


class Burner:
    """Keeps ``cores`` cores busy (the contended case: a user's machine is never idle)."""

    def __init__(self, cores: int):
        self.procs = [subprocess.Popen([sys.executable, "-c", "while True: pass"])
                      for _ in range(cores)]

    def stop(self):
        for p in self.procs:
            p.kill()


def warm_up(model_or_workload: str, data: str | None = None) -> None:
    """Compile and cache every kernel before timing: the first process after a code change
    would otherwise compile the step-loop kernels inside its timed phase. ``warm_up(model,
    data)`` (a bed) or ``warm_up(workload)``."""
    if data is None:
        run_jkrdem(None, "jkr", 3, 1, workload=model_or_workload)
    else:
        run_jkrdem(data, model_or_workload, 3, 1)


def beds(args, results):
    for model in args.models:
        for size in args.sizes:
            data = str(DATA_DIR / SIZES[size])
            warm_up(model, data)
            for threads in args.threads:
                rows = []
                for k in range(args.pairs):
                    a = run_jkrdem(data, model, args.steps or 2000, threads)
                    b = run_lammps(data, model, args.steps or 2000, threads)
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


def run_jkrdem_ranks(ranks: int, argv: list[str]) -> dict:
    """bench/run_jkrdem.py ARGV on ``ranks`` MPI ranks (one thread each), from the mpich
    wheel's mpiexec (rank 0 prints the JSON line)."""
    mpiexec = Path(sys.executable).parent / "mpiexec"
    cmd = [str(mpiexec), "-n", str(ranks), sys.executable, str(HERE / "run_jkrdem.py"),
           "--threads", "1", *argv]
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    out = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if out.returncode != 0:
        raise RuntimeError(f"jkrdem on {ranks} ranks failed:\n{out.stderr[-3000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def _summarise(name: str, rows: list, keys) -> dict:
    summary = {"workload": name, "pairs": rows,
               **{f"{key}_{stat}": f([r[key] for r in rows]) for key in keys
                  for stat, f in (("min", min), ("median", statistics.median), ("max", max))}}
    print(f"{name}: " + "; ".join(
        f"{key} median {summary[key + '_median']:.2f} ({summary[key + '_min']:.2f}-"
        f"{summary[key + '_max']:.2f})" for key in keys), flush=True)
    return summary


# the pour's balance: every 500 steps (its bed grows fast), by count + pairs (domain/balance.py)
POUR_BALANCE = "bal all balance 500 1.05 shift z 10 1.05 weight neigh 1.0"


def mpi(args, results):
    """2 MPI ranks (one thread each), run in turn with what they are compared with:
    the beds of --sizes on 2 ranks against 1 rank and against LAMMPS on 2 ranks; weak scaling
    (a 50k bed on 1 rank against a 100k bed of the same tiles on 2 ranks, 1 x 2 x 1 grid); the
    pour (20k, tall box: 1 x 1 x 2 grid) on 2 ranks with fix balance (POUR_BALANCE) against
    1 rank."""
    steps = args.steps or 2000
    for model in args.models:
        for size in args.sizes:
            data = str(DATA_DIR / SIZES[size])
            warm_up(model, data)
            rows = []
            for k in range(args.pairs):
                one = run_jkrdem(data, model, steps, 1)
                two = run_jkrdem_ranks(2, ["--model", model, "--steps", str(steps), "--data",
                                           data, "--processors", "2 1 1"])
                lmp = run_lammps(data, model, steps, 2)
                rows.append({"one": one, "two": two, "lammps2": lmp,
                             "speedup": two["pps"] / one["pps"],
                             "vs_lammps": two["pps"] / lmp["pps"]})
                print(f"  {model}-bed {size} pair {k + 1}: 1 rank {one['pps']:.3g}, 2 ranks "
                      f"{two['pps']:.3g}, LAMMPS 2 ranks {lmp['pps']:.3g}", flush=True)
            results["mpi"].append(_summarise(f"{model}-bed-{size}", rows,
                                             ("speedup", "vs_lammps")))
    rows = []
    for k in range(args.pairs):
        one = run_jkrdem(None, "jkr", steps, 1, tile=(5, 1))
        two = run_jkrdem_ranks(2, ["--model", "jkr", "--steps", str(steps), "--tile", "5", "2",
                                   "--processors", "1 2 1"])
        # per rank the same particles and steps: efficiency = time on 1 / time on 2
        rows.append({"one": one, "two": two, "efficiency": one["timed_s"] / two["timed_s"]})
        print(f"  weak scaling pair {k + 1}: 1 x {one['n']} in {one['timed_s']:.3g} s, "
              f"2 x {two['n'] // 2} in {two['timed_s']:.3g} s", flush=True)
    results["mpi"].append(_summarise("weak 2 x 50k vs 1 x 50k", rows, ("efficiency",)))
    rows = []
    pour_steps = args.pour_steps
    for k in range(args.pairs if args.mpi_pour else 0):
        one = run_jkrdem(None, "jkr", pour_steps, 1, workload="pour")
        two = run_jkrdem_ranks(2, ["--workload", "pour", "--steps", str(pour_steps),
                                   "--fix", POUR_BALANCE])
        rows.append({"one": one, "two": two, "speedup": two["pps"] / one["pps"]})
        print(f"  pour pair {k + 1}: 1 rank {one['pps']:.3g}, 2 ranks with fix balance "
              f"{two['pps']:.3g}", flush=True)
    if rows:
        results["mpi"].append(_summarise("pour with fix balance", rows, ("speedup",)))


def pour(args, results):
    """pour-20k against LAMMPS (bench.in), the steps of --pour-steps (20,000 by its definition)."""
    results["pour"].extend(paired("pour", args, args.pour_steps))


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
    """Time from process start to the first step, 10k bed, jkr/general with a plane wall:
    ``cold`` with empty numba and kernel caches (everything compiled), ``new_combination`` with
    the package's kernels cached but not this model combination's (a user's first run of a new
    model: its pair and wall kernels compiled), ``warm`` with everything cached. Three cold,
    five new-combination and fifteen warm starts (the cheap ones more often: each process runs
    "fast" or "slow" on this shared machine), medians."""
    data = str(DATA_DIR / SIZES["10k"])
    run_jkrdem(data, "jkr", 0, 1)        # the package's own kernels cached
    cold, new, warm = [], [], []
    for rep in range(5):
        if rep < 3:
            with tempfile.TemporaryDirectory() as tmp:
                env = {"NUMBA_CACHE_DIR": f"{tmp}/numba", "JKRDEM_CACHE_DIR": f"{tmp}/kernels"}
                cold.append(run_jkrdem(data, "jkr", 0, 1, env_extra=env)["startup_s"])
        with tempfile.TemporaryDirectory() as tmp:
            env = {"JKRDEM_CACHE_DIR": f"{tmp}/kernels"}
            new.append(run_jkrdem(data, "jkr", 0, 1, env_extra=env)["startup_s"])
            for _ in range(3):
                warm.append(run_jkrdem(data, "jkr", 0, 1, env_extra=env)["startup_s"])
    med = statistics.median
    results["startup"] = {"cold_s": med(cold), "new_combination_s": med(new), "warm_s": med(warm),
                          "cold_all": cold, "new_combination_all": new, "warm_all": warm}
    print(f"start-up to the first step, 10k particles (medians): cold {med(cold):.1f} s "
          f"{[round(c, 1) for c in cold]}, new model combination {med(new):.1f} s "
          f"{[round(c, 1) for c in new]}, warm {med(warm):.2f} s {[round(c, 2) for c in warm]}",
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


def _stats(values) -> dict:
    values = list(values)
    return {"min": min(values), "median": statistics.median(values), "max": max(values)}


def _lammps_vars(w: Workload, neighbor: str) -> dict:
    return {"DT": repr(w.dt), "NEIGH": neighbor}


def paired(name: str, args, steps: int | None = None, lammps_neighbors=("bin",),
           reference: str | None = None) -> list[dict]:
    """``WORKLOADS[name]``, jkrdem (A) against LAMMPS (B, one run per entry of
    ``lammps_neighbors``) in fresh processes, A B A B ..., per thread count; with ``reference``
    (a monodisperse bed of the same N) also jkrdem on it in the same round, so that jkrdem's
    throughput on the workload can be set against the bed's."""
    w = WORKLOADS[name]
    steps = steps or args.steps or w.steps
    data = str(w.path)
    warm_up(name)
    if reference:
        warm_up(reference)
    summaries = []
    for threads in args.threads:
        rows = []
        for k in range(args.pairs):
            row = {"jkrdem": run_jkrdem(None, w.model, steps, threads, workload=name,
                                        neighbor=args.jkrdem_neighbor)}
            for neigh in lammps_neighbors:
                b = run_lammps(data, w.model, steps, threads, input_file=w.lammps_input,
                               extra_vars=_lammps_vars(w, neigh))
                row[f"lammps_{neigh}"] = b
                row[f"ratio_{neigh}"] = row["jkrdem"]["pps"] / b["pps"]
            if reference:
                row["jkrdem_reference"] = run_jkrdem(None, WORKLOADS[reference].model, steps,
                                                     threads, workload=reference,
                                                     neighbor=args.jkrdem_neighbor)
                row["throughput_vs_reference"] = (row["jkrdem"]["pps"]
                                                  / row["jkrdem_reference"]["pps"])
            main_neigh = "multi" if "multi" in lammps_neighbors else lammps_neighbors[0]
            row["lammps"], row["ratio"] = row[f"lammps_{main_neigh}"], row[f"ratio_{main_neigh}"]
            rows.append(row)
            a = row["jkrdem"]
            text = " ".join(f"LAMMPS-{n} {row[f'lammps_{n}']['pps']:.3g} (ratio "
                            f"{row[f'ratio_{n}']:.2f})" for n in lammps_neighbors)
            if reference:
                text += (f"; jkrdem {reference} {row['jkrdem_reference']['pps']:.3g} "
                         f"(workload/bed {row['throughput_vs_reference']:.2f})")
            print(f"  {name} N={a['n']} {steps} steps, {threads} thr/rank pair {k + 1}: jkrdem "
                  f"{a['pps']:.3g} p-steps/s ({a['ns_per_particle_step']:.0f} ns, "
                  f"{a['builds']} builds)  {text}", flush=True)
        summary = {"workload": name, "n": rows[0]["jkrdem"]["n"], "steps": steps,
                   "threads": threads, "pairs": rows,
                   "jkrdem_pps_median": statistics.median(r["jkrdem"]["pps"] for r in rows),
                   "jkrdem_rss_mb": max(r["jkrdem"]["rss_peak_mb"] for r in rows)}
        for neigh in lammps_neighbors:
            st = _stats(r[f"ratio_{neigh}"] for r in rows)
            summary[f"ratio_{neigh}"] = st
            summary[f"lammps_{neigh}_pps_median"] = statistics.median(
                r[f"lammps_{neigh}"]["pps"] for r in rows)
            summary[f"lammps_{neigh}_rss_mb"] = max(r[f"lammps_{neigh}"]["rss_peak_mb"] for r in rows)
        # the ratio that counts: against LAMMPS multi where it ran, else the first
        main_neigh = "multi" if "multi" in lammps_neighbors else lammps_neighbors[0]
        summary.update(ratio_min=summary[f"ratio_{main_neigh}"]["min"],
                       ratio_median=summary[f"ratio_{main_neigh}"]["median"],
                       ratio_max=summary[f"ratio_{main_neigh}"]["max"], ratio_against=main_neigh)
        line = (f"{name} {threads} thr/rank: jkrdem {summary['jkrdem_pps_median']:.3g} p-steps/s; "
                + "; ".join(f"vs LAMMPS {n} {summary[f'lammps_{n}_pps_median']:.3g}: ratio median "
                            f"{summary[f'ratio_{n}']['median']:.2f} (min "
                            f"{summary[f'ratio_{n}']['min']:.2f}, max {summary[f'ratio_{n}']['max']:.2f})"
                            for n in lammps_neighbors))
        if reference:
            summary["reference"] = reference
            summary["reference_pps_median"] = statistics.median(
                r["jkrdem_reference"]["pps"] for r in rows)
            summary["throughput_vs_reference"] = _stats(r["throughput_vs_reference"] for r in rows)
            line += (f"; jkrdem {reference} {summary['reference_pps_median']:.3g} p-steps/s, "
                     f"workload/bed median {summary['throughput_vs_reference']['median']:.2f}")
        print(line, flush=True)
        summaries.append(summary)
    return summaries


def intruder(args, results):
    """intruder-20k against LAMMPS multi and bin; jkrdem on hertz-bed-20k beside it."""
    results["intruder"].extend(paired("intruder", args, lammps_neighbors=tuple(args.lammps_neighbor),
                                      reference="hertz-bed-20k"))


def psd(args, results):
    """psd-20k against LAMMPS multi and bin; jkrdem on jkr-bed-20k beside it."""
    results["psd"].extend(paired("psd", args, lammps_neighbors=tuple(args.lammps_neighbor),
                                 reference="jkr-bed-20k"))


def small(args, results):
    """small-2k (closed box, 5 walls, 5000 steps) against LAMMPS."""
    results["small"].extend(paired("small", args))


def drum(args, results):
    """jkrdem alone: the drum turning (move/mesh rotate) against the drum at rest with the same
    wall velocity as a conveyor (surface_ang_vel), both from bench/data/drum-turning.restart."""
    steps = args.steps or 2000
    for case in ("drum-move", "drum-conveyor"):
        warm_up(case)
    for threads in args.threads:
        rows = []
        for k in range(args.pairs):
            a = run_jkrdem(None, "jkr", steps, threads, workload="drum-move")
            b = run_jkrdem(None, "jkr", steps, threads, workload="drum-conveyor")
            rows.append({"move": a, "conveyor": b,
                         "ratio": a["ns_per_particle_step"] / b["ns_per_particle_step"],
                         "cpu_ratio": a["cpu_s"] / b["cpu_s"]})
            print(f"  drum {steps} steps, {threads} thr pair {k + 1}: move/mesh "
                  f"{a['ns_per_particle_step']:.0f} ns per particle-step, conveyor "
                  f"{b['ns_per_particle_step']:.0f} ns, ratio {rows[-1]['ratio']:.2f} "
                  f"(KE {a['flow']['ke']:.3g} / {b['flow']['ke']:.3g} J)", flush=True)
        summary = {"workload": "drum", "n": rows[0]["move"]["n"], "steps": steps,
                   "threads": threads, "pairs": rows,
                   "move_ns_median": statistics.median(r["move"]["ns_per_particle_step"] for r in rows),
                   "conveyor_ns_median": statistics.median(r["conveyor"]["ns_per_particle_step"]
                                                           for r in rows),
                   "ratio": _stats(r["ratio"] for r in rows),
                   "cpu_ratio": _stats(r["cpu_ratio"] for r in rows)}
        summary.update(ratio_min=summary["ratio"]["min"], ratio_median=summary["ratio"]["median"],
                       ratio_max=summary["ratio"]["max"])
        results["drum"].append(summary)
        print(f"drum {threads} thr: move/mesh {summary['move_ns_median']:.0f} ns per particle-step, "
              f"conveyor {summary['conveyor_ns_median']:.0f} ns; ratio move/conveyor median "
              f"{summary['ratio_median']:.2f} (min {summary['ratio_min']:.2f}, max "
              f"{summary['ratio_max']:.2f})", flush=True)


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--suite", default="standard", help="standard = startup + beds",
                   choices=("standard", "beds", "pour", "scaling", "startup", "mesh", "all",
                            "intruder", "psd", "small", "drum", "issue10", "mpi"))
    p.add_argument("--models", nargs="+", default=["jkr", "hertz"])
    p.add_argument("--sizes", nargs="+", default=["10k", "100k"], choices=list(SIZES))
    p.add_argument("--threads", nargs="+", type=int, default=[1, 2])
    p.add_argument("--pairs", type=int, default=3)
    p.add_argument("--steps", type=int, default=None,
                   help="timed steps (default: beds 2000, each workload its own: intruder, psd "
                   "and drum 2000, small 5000; pour: --pour-steps)")
    p.add_argument("--pour-steps", type=int, default=20000)
    p.add_argument("--mpi-pour", type=int, default=1, help="--suite mpi: 0 leaves out the pour")
    p.add_argument("--scaling-steps", type=int, default=200)
    p.add_argument("--load", type=int, default=0, help="cores to keep busy while measuring")
    p.add_argument("--lammps-neighbor", nargs="+", default=["multi", "bin"],
                   choices=("multi", "bin"), help="LAMMPS neighbour styles for intruder and psd")
    p.add_argument("--jkrdem-neighbor", default="default", choices=("default", "bin", "multi"),
                   help="jkrdem neighbour style (default: its own choice)")
    p.add_argument("--out", type=Path)
    args = p.parse_args(argv)
    try:
        lammps_env.lmp_command(max(args.threads))
    except FileNotFoundError as exc:
        if args.suite not in ("scaling", "startup", "mesh", "drum"):
            sys.exit(f"bench/run.py: {exc}")
    suites = {"all": ("startup", "beds", "pour", "scaling", "mesh"),
              "standard": ("startup", "beds"),
              "issue10": ("intruder", "psd", "pour", "small", "drum")}.get(args.suite, (args.suite,))
    needs = {"beds": [SIZES[s][:-5] for s in args.sizes], "pour": ["pour-20k"],
             "scaling": ["jkr-bed-100k"], "intruder": ["intruder-20k", "jkr-bed-20k"],
             "psd": ["psd-20k", "jkr-bed-20k"], "small": ["small-2k"], "drum": ["drum-turning"],
             "mpi": [SIZES[s][:-5] for s in args.sizes] + ["pour-20k"]}
    make_data.main(["--only", "jkr-bed-10k", *(f for name in suites for f in needs.get(name, ()))])
    results = {"machine": machine(), "args": {k: str(v) for k, v in vars(args).items()},
               "beds": [], "pour": [], "scaling": [], "mesh": [], "intruder": [], "psd": [],
               "small": [], "drum": [], "mpi": []}
    burner = Burner(args.load) if args.load else None
    try:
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
