"""Coarse-graining study: does a JKR bed with l = 2 reproduce the l = 1 bed?

    cd examples/coarse_graining && python run.py [--fine-seeds N] [--coarse-seeds N]
                                                 [--only pack|heap] [--force]

Runs in.pack (bulk packing fraction of a poured bed) and in.heap2d (angle of repose of a
collapsed column) with the original spheres (l = 1, mean radius 1 mm) and coarse-grained
(`coarsegraining 2`, radius 2 mm, 1/8 as many particles), the coarse ones under both adhesion
rules (w x l, the default, and `adhesion_scaling quadratic`, w x l^2), each over several seeds
(defaults: packing 2 seeds at l = 1 and 6 per rule at l = 2, heap 3 and 8); prints every
figure, the means with their standard errors, the differences against l = 1, the scaling lines
of the coarse log, and draws coarse_graining.png. Each run works in runs/ (its dump and log are kept;
a run whose dump is there is not repeated unless --force); results.json gets the numbers.
One core: `jkrdem run --threads 1`.
"""
from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from analysis import bulk_packing, heap_angles, read_dump

# (insertion seed, radius seed): primes, as LIGGGHTS asks
SEEDS = [(32452843, 15485863), (32452867, 15485917), (32452883, 15485927),
         (32452909, 15485933), (32452919, 15485941), (32452921, 15485959),
         (32452997, 15485989), (32453011, 15485993)]
FINE_SEEDS = {"pack": 2, "heap": 3}         # defaults: seeds of the l = 1 runs
COARSE_SEEDS = {"pack": 6, "heap": 8}       # and of each l = 2 rule (1/8 the particles: cheap)
CASES = [(1, "linear"), (2, "linear"), (2, "quadratic")]     # (l, adhesion scaling)
LABEL = {(1, "linear"): "l = 1", (2, "linear"): "l = 2, w x l",
         (2, "quadratic"): "l = 2, w x l^2"}
SCRIPT = {"pack": "in.pack", "heap": "in.heap2d"}
BOX_SIDE = 0.024           # in.pack's periodic box side (m), the default of its variable L


def jkrdem() -> str:
    exe = Path(sys.executable).with_name("jkrdem")
    return str(exe) if exe.exists() else "jkrdem"


def run_case(study: str, l: int, scaling: str, seed: tuple[int, int], workdir: Path,
             extra: dict | None = None, force: bool = False) -> tuple[Path, Path, float]:
    """Run one case of SCRIPT[study]; returns (dump, log, wall seconds; 0 when reused)."""
    prefix = "final" if study == "pack" else "heap"
    dump = workdir / f"{prefix}_l{l}_{scaling}_s{seed[0]}.txt"
    log = workdir / f"{study}_l{l}_{scaling}_s{seed[0]}.log"
    if dump.exists() and log.exists() and not force:
        return dump, log, 0.0
    cmd = [jkrdem(), "run", str(HERE / SCRIPT[study]), "-var", "l", str(l), "-var", "scaling",
           scaling, "-var", "seed", str(seed[0]), "-var", "tseed", str(seed[1]),
           "--threads", "1", "--quiet", "--log", log.name]
    for k, v in (extra or {}).items():
        cmd += ["-var", k, str(v)]
    start = time.perf_counter()
    subprocess.run(cmd, cwd=workdir, check=True)
    return dump, log, time.perf_counter() - start


def scaling_lines(log: Path) -> list[str]:
    out = []
    for line in log.read_text().splitlines():
        if ((line.startswith("coarsegraining ") and line.split()[1][:1].isdigit())
                or line.startswith("neighbor: skin") or "pair types 1-1" in line) \
                and line not in out:
            out.append(line)
    return out


def loop_seconds(log: Path) -> float:
    """The run's compute time: the sum of its 'Loop time of X s' lines."""
    return sum(float(line.split()[3]) for line in log.read_text().splitlines()
               if line.startswith("Loop time of "))


def summary(values: list[float]) -> tuple[float, float, float]:
    """Mean, sample standard deviation (seed to seed) and standard error of the mean."""
    a = np.asarray(values, float)
    if len(a) < 2:
        return float(a.mean()), math.nan, math.nan
    std = float(a.std(ddof=1))
    return float(a.mean()), std, std / math.sqrt(len(a))


def study(name: str, args, workdir: Path, extra: dict | None = None) -> dict:
    results, walls = {}, {}
    for l, scaling in CASES:
        n = (args.fine_seeds or FINE_SEEDS[name]) if l == 1 else \
            (args.coarse_seeds or COARSE_SEEDS[name])
        rows = []
        for seed in SEEDS[:n]:
            dump, log, _ = run_case(name, l, scaling, seed, workdir, extra, args.force)
            wall = loop_seconds(log)
            p = read_dump(dump)
            if name == "pack":
                b = bulk_packing(p, BOX_SIDE ** 2)
                rows.append({"seed": seed[0], "value": b["phi"], "n": b["n"],
                             "n_slab": b["n_slab"], "slab": [b["lo"], b["hi"]], "wall_s": wall})
            else:
                h = heap_angles(p)
                rows.append({"seed": seed[0], "value": h["angle"], "left": h["left"],
                             "right": h["right"], "n": len(p["x"]),
                             "height": h["height"], "wall_s": wall})
        results[f"l{l}_{scaling}"] = rows
        walls[f"l{l}_{scaling}"] = sum(r["wall_s"] for r in rows)
    return {"runs": results, "wall_s": walls}


def report(name: str, res: dict) -> dict:
    what = "bulk packing fraction" if name == "pack" else "angle of repose (deg)"
    print(f"\n== {what} ({SCRIPT[name]}) ==")
    out = {}
    ref = ref_se = None
    for l, scaling in CASES:
        rows = res["runs"][f"l{l}_{scaling}"]
        vals = [r["value"] for r in rows]
        mean, std, se = summary(vals)
        key = f"l{l}_{scaling}"
        out[key] = {"mean": mean, "std": std, "se": se, "n_seeds": len(vals), "values": vals,
                    "seeds": [r["seed"] for r in rows], "particles": [r["n"] for r in rows]}
        if name == "heap":
            out[key]["flanks"] = [[r["left"], r["right"]] for r in rows]
        fmt = "{:.4f}" if name == "pack" else "{:.2f}"
        each = ", ".join(fmt.format(v) for v in vals)
        extra = ""
        if name == "heap":
            extra = "\n  {:<16} flanks left/right: ".format("") + ", ".join(
                f"{r['left']:.1f}/{r['right']:.1f}" for r in rows)
        print(f"  {LABEL[(l, scaling)]:<16} {fmt.format(mean)} (seed-to-seed sd "
              f"{fmt.format(std)}, standard error {fmt.format(se)}; {len(vals)} seeds, "
              f"{rows[0]['n']} particles)\n  {'':<16} each: {each}{extra}")
        if l == 1:
            ref, ref_se = mean, se
            continue
        err = math.sqrt(np.nansum([se ** 2, ref_se ** 2]))
        if name == "pack":
            d, e = mean / ref - 1.0, err / ref
            out[key].update(difference=d, difference_se=e)
            print(f"  {'':<16} difference to l = 1: {100 * d:+.2f} % +- {100 * e:.2f} % "
                  f"(bound 2 %): {'within' if abs(d) < 0.02 else 'OUTSIDE'}")
        else:
            d = mean - ref
            out[key].update(difference=d, difference_se=err)
            print(f"  {'':<16} difference to l = 1: {d:+.2f} deg +- {err:.2f} deg "
                  f"(bound 2 deg): {'within' if abs(d) < 2.0 else 'OUTSIDE'}")
    print("  compute time, all seeds (s): " + ", ".join(
        f"{LABEL[(l, s)]} {res['wall_s'][f'l{l}_{s}']:.0f}" for l, s in CASES))
    return out


def plot(workdir: Path, results: dict, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from analysis import packing_profile
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6), gridspec_kw={"width_ratios": [2, 3, 2]})
    colours = {(1, "linear"): "k", (2, "linear"): "C0", (2, "quadratic"): "C3"}
    seed = SEEDS[0][0]
    if "pack" in results:
        ax = axes[0]
        for l, s in CASES:
            p = read_dump(workdir / f"final_l{l}_{s}_s{seed}.txt")
            b = bulk_packing(p, BOX_SIDE ** 2)
            zc, phi = packing_profile(p, BOX_SIDE ** 2, b["diameter"] / 2)
            ax.plot(phi, zc * 1e3, "-", color=colours[(l, s)], lw=1, label=LABEL[(l, s)])
            ax.axhspan(b["lo"] * 1e3, b["hi"] * 1e3, color=colours[(l, s)], alpha=0.05)
            m = results["pack"][f"l{l}_{s}"]["mean"]
            ax.plot([m, m], [b["lo"] * 1e3, b["hi"] * 1e3], "--", color=colours[(l, s)], lw=1)
        ax.set_xlabel("solid fraction of slabs (half a diameter)")
        ax.set_ylabel("height z (mm)")
        ax.set_xlim(0.3, 0.75)
        ax.set_title(f"in.pack, seed {seed}; dashed: bulk means")
        ax.legend(loc="upper right", fontsize=8)
    if "heap" in results:
        ax = axes[1]
        for l, s in CASES:
            p = read_dump(workdir / f"heap_l{l}_{s}_s{seed}.txt")
            h = heap_angles(p)
            prof = h["profile"]
            ax.plot(prof[:, 0] * 1e3, prof[:, 1] * 1e3, ".-", ms=3, lw=0.6,
                    color=colours[(l, s)], label=f"{LABEL[(l, s)]}: {h['angle']:.1f}°")
            for f, a, b in h["fits"]:
                if len(f) >= 3:
                    xs = np.array([f[:, 0].min(), f[:, 0].max()])
                    ax.plot(xs * 1e3, (a * xs + b) * 1e3 + 3, "-", lw=2.5, alpha=0.8,
                            color=colours[(l, s)])
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("surface height (mm)")
        ax.set_xlim(-90, 90)
        ax.set_title(f"in.heap2d surface profiles, seed {seed}\n(flank fits drawn 3 mm above)")
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.5), ncol=3)
    ax = axes[2]
    for k, (name, unit) in enumerate((("pack", "packing fraction"), ("heap", "angle (deg)"))):
        if name not in results:
            continue
        sub = ax if k == 0 else ax.twinx()
        for j, (l, s) in enumerate(CASES):
            r = results[name][f"l{l}_{s}"]
            xpos = 4 * k + j
            sub.errorbar([xpos], [r["mean"]], yerr=[0 if math.isnan(r["se"]) else r["se"]],
                         fmt="o", color=colours[(l, s)], capsize=3)
            sub.plot([xpos] * len(r["values"]), r["values"], ".", color=colours[(l, s)],
                     alpha=0.4)
        sub.set_ylabel(unit)
    ax.set_xticks([1, 5], ["packing fraction\n(left axis)", "angle of repose\n(right axis)"])
    ax.set_title("seeds (dots), mean +- standard error\nblack: l = 1, blue: l = 2 w x l, "
                 "red: l = 2 w x l^2", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fine-seeds", type=int, default=0, help="default: 2 (pack), 3 (heap)")
    ap.add_argument("--coarse-seeds", type=int, default=0, help="default: 6 (pack), 8 (heap)")
    ap.add_argument("--only", choices=["pack", "heap"])
    ap.add_argument("--force", action="store_true", help="repeat runs whose dump exists")
    args = ap.parse_args(argv)
    workdir = HERE / "runs"
    workdir.mkdir(exist_ok=True)
    results = {}
    for name in ("pack", "heap"):
        if args.only and args.only != name:
            continue
        res = study(name, args, workdir)
        results[name] = report(name, res)
        results[name]["wall_s"] = res["wall_s"]
    first = "pack" if "pack" in results else "heap"
    coarse_log = workdir / f"{first}_l2_linear_s{SEEDS[0][0]}.log"
    print("\nthe coarse log states the scalings (" + coarse_log.name + "):")
    for line in scaling_lines(coarse_log):
        print("  " + line)
    (HERE / "results.json").write_text(json.dumps(results, indent=1))
    plot(workdir, results, HERE / "coarse_graining.png")
    print("-> coarse_graining.png, results.json")
    return results


if __name__ == "__main__":
    main()
